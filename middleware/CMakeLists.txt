# The DDS layer of dds-swarm (namespace swarm::middleware), shared by swarm-sim and the agents:
# transport (participant), topics and their QoS, a node helper, the liveliness keeper
# (docs/protocol.md, docs/network.md).
# Transport options, QoS sizing and the topic table need no Fast DDS (`swarm` uses them too).
swarm_add_library(swarm_transport_options SOURCES transport_options.cpp peer_resolution.cpp)
swarm_add_library(swarm_transport_cli SOURCES transport_cli.cpp
  DEPS swarm_transport_options CLI11::CLI11)
swarm_add_library(swarm_qos_sizing SOURCES qos_sizing.cpp)
swarm_add_library(swarm_run_id SOURCES run_id.cpp)  # run ids: parse, format, choose
# THE topic table (names, types, directions, QoS per mode) and its markdown rendering.
swarm_add_library(swarm_topic_table SOURCES topic_table.cpp DEPS swarm_qos_sizing)
if(SWARM_BUILD_DDS)
  swarm_add_library(swarm_participant SOURCES participant.cpp
    DEPS fastrtps swarm_transport_options spdlog::spdlog)
  swarm_add_library(swarm_topics SOURCES topics.cpp DEPS fastrtps swarm_idl swarm_topic_table)
  swarm_add_library(swarm_liveliness_keeper SOURCES liveliness_keeper.cpp
    DEPS fastrtps swarm_qos_sizing)
  swarm_add_library(swarm_dds_node SOURCES dds_node.cpp DEPS swarm_participant swarm_topics)
  # msgs <-> model conversions used by swarm-sim and SwarmAgent (no validation, no endpoints).
  swarm_add_library(swarm_conversions SOURCES conversions.cpp
    DEPS swarm_idl swarm_qos_sizing swarm_inbox swarm_duplicate_check swarm_scenario
    swarm_scenario_yaml)
endif()
