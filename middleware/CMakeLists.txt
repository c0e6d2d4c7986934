# The DDS layer of dds-swarm (namespace swarm::middleware), shared by swarm-sim and the agents:
# transport (participant), topics and their QoS, a node helper, the liveliness keeper
# (docs/protocol.md, docs/network.md). QoS sizing needs no Fast DDS.
swarm_add_library(swarm_qos_sizing SOURCES qos_sizing.cpp)
if(SWARM_BUILD_DDS)
  swarm_add_library(swarm_participant SOURCES participant.cpp
    DEPS fastrtps PRIVATE_DEPS CLI11::CLI11)
  swarm_add_library(swarm_topics SOURCES topics.cpp DEPS fastrtps swarm_idl swarm_qos_sizing)
  swarm_add_library(swarm_liveliness_keeper SOURCES liveliness_keeper.cpp
    DEPS fastrtps swarm_qos_sizing)
  swarm_add_library(swarm_dds_node SOURCES dds_node.cpp DEPS swarm_participant swarm_topics)
endif()
