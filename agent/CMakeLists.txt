# The agent: its pure decision parts, the public SwarmAgent library and the swarm-agent
# process (the DDS layer it uses is middleware/).
# The stock agent's decision, without DDS.
swarm_add_library(swarm_agent_core SOURCES agent_core.cpp
  DEPS swarm_guidance swarm_neighbour_candidates swarm_assignment swarm_scenario)
# To whom an agent's Pose goes (pose peers with hysteresis), without DDS.
swarm_add_library(swarm_pose_recipients SOURCES pose_recipients.cpp)
# The stock agent's Pose addressing tick by tick (recipients ahead of need), without DDS.
swarm_add_library(swarm_pose_addressing SOURCES pose_addressing.cpp
  DEPS swarm_agent_core swarm_pose_recipients)
# Is another agent already flying this UAV? The joiner's verdict, without DDS.
swarm_add_library(swarm_duplicate_check SOURCES duplicate_check.cpp)
# Which ticks per-tick samples are accepted for, without DDS.
swarm_add_library(swarm_tick_window SOURCES tick_window.cpp)
# What an agent does with each row and pose it receives (accept / keep / hold / refuse), without DDS.
swarm_add_library(swarm_inbox SOURCES inbox.cpp DEPS swarm_tick_window swarm_agent_core)
# What of those rows and poses a decision uses (the age rule, MODEL.md §9), without DDS.
swarm_add_library(swarm_age_rule SOURCES age_rule.cpp DEPS swarm_inbox)
# The emulated links of a scenario's `links:` at a receiving agent (MODEL.md §10), without DDS.
swarm_add_library(swarm_link_filter SOURCES link_filter.cpp DEPS swarm_age_rule swarm_links)
# Who speaks for the sim (the pinned participant) and roster checks, without DDS.
swarm_add_library(swarm_sim_trust SOURCES sim_trust.cpp DEPS swarm_inbox)
# SwarmAgent: joining, the tick protocol, validation, liveliness; a Policy decides.
swarm_add_library(swarm_agent SOURCES swarm_agent.cpp swarm_agent_join.cpp swarm_agent_tick.cpp
  DEPS swarm_agent_core swarm_pose_addressing swarm_duplicate_check swarm_inbox swarm_age_rule swarm_link_filter swarm_sim_trust swarm_dds_node
    swarm_liveliness_keeper swarm_assignment_digest swarm_participant swarm_link_metrics spdlog::spdlog
  PRIVATE_DEPS swarm_conversions)

add_executable(swarm-agent main.cpp)
target_link_libraries(swarm-agent PRIVATE swarm_agent swarm_run_id swarm_transport_cli spdlog::spdlog)
swarm_warnings(swarm-agent)
set_target_properties(swarm-agent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS swarm-agent RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})


# An agent with its own allocator and controller, built on the public SwarmAgent library;
# also buildable out of tree against the installed package (agent/examples/CMakeLists.txt).
# The executable lands next to swarm-agent: ${PROJECT_BINARY_DIR}/custom_agent.
add_subdirectory(examples)
