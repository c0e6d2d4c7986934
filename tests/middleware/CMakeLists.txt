# middleware/: the transport options and their one command line, the participant QoS checks,
# the topic table and the QoS built from it (unit: no participant is created), and real
# loopback pub/sub (integration, serial: it binds the ports of domains 227, 228, 229).
swarm_add_test(transport_options_test SOURCES transport_options_test.cpp
  DEPS swarm_transport_cli swarm_test_support_lib LABELS unit)
swarm_add_test(participant_test SOURCES participant_test.cpp
  DEPS swarm_participant swarm_topics swarm_test_support_lib LABELS unit)
# Peer names and interface subnets: syntax, backoff, retries and the timeout error with an
# injected resolver and clock (no DNS query; "localhost" only from /etc/hosts).
swarm_add_test(peer_resolution_test SOURCES peer_resolution_test.cpp
  DEPS swarm_participant LABELS unit)
swarm_add_test(topic_table_test SOURCES topic_table_test.cpp
  DEPS swarm_topic_table LABELS unit)
target_compile_definitions(topic_table_test PRIVATE
  SWARM_PROTOCOL_MD="${PROJECT_SOURCE_DIR}/docs/protocol.md")
swarm_add_test(topics_qos_test SOURCES topics_qos_test.cpp
  DEPS swarm_topics LABELS unit)
swarm_add_test(participant_pubsub_test SOURCES participant_pubsub_test.cpp
  DEPS swarm_participant swarm_topics swarm_idl swarm_test_support_lib LABELS integration SERIAL)
# msgs <-> model round trips.
swarm_add_test(conversions_test SOURCES conversions_test.cpp DEPS swarm_conversions LABELS unit)
swarm_add_test(run_id_test SOURCES run_id_test.cpp DEPS swarm_run_id LABELS unit)
# A malformed sample is refused by deserialize(), never thrown into a listener.
swarm_add_test(guarded_type_test SOURCES guarded_type_test.cpp DEPS swarm_topics swarm_idl LABELS unit)
