# Transport checks, argument parsing, XML profiles and a loopback pub/sub, direct and through the
# discovery server (domains 227, 228, 229).
swarm_add_test(participant_test SOURCES participant_test.cpp
  DEPS swarm_participant swarm_topics CLI11::CLI11 LABELS unit)
