# The DDS layer of dds-swarm (namespace swarm::middleware), shared by swarm-sim and the agents:
# transport (participant), topics and their QoS, a node helper (docs/protocol.md, docs/network.md).
if(SWARM_BUILD_DDS)
  swarm_add_library(swarm_participant SOURCES participant.cpp
    DEPS fastrtps PRIVATE_DEPS CLI11::CLI11)
  swarm_add_library(swarm_topics SOURCES topics.cpp DEPS fastrtps swarm_idl)
  swarm_add_library(swarm_dds_node SOURCES dds_node.cpp DEPS swarm_participant swarm_topics)
endif()
