# The plant and the in-process simulator: built from the same common/ and allocator/ code that
# the distributed processes use.
swarm_add_library(swarm_failsafe SOURCES failsafe.cpp DEPS swarm_scenario)
swarm_add_library(swarm_plant SOURCES plant.cpp DEPS swarm_vehicle_step swarm_scenario swarm_failsafe swarm_worker_pool)
swarm_add_library(swarm_swarm_guidance SOURCES swarm_guidance.cpp linked_tables.cpp
  DEPS swarm_plant swarm_guidance swarm_neighbour_grid swarm_run_metrics swarm_links swarm_worker_pool)
swarm_add_library(swarm_run_outputs SOURCES run_outputs.cpp DEPS swarm_run_metrics swarm_worker_pool)
# Which agent flies which UAV (ready / lost / rejoin / lease flaps), without DDS.
swarm_add_library(swarm_seats SOURCES seats.cpp)
# The verdict on one received Control (content first, then the sender), without DDS.
swarm_add_library(swarm_control_check SOURCES control_check.cpp DEPS swarm_assignment)
# summary.json's "distributed" section, without DDS.
swarm_add_library(swarm_distributed_summary SOURCES distributed_summary.cpp
  DEPS swarm_link_metrics nlohmann_json::nlohmann_json)
# The agents' reported tables under emulated links, as the decisions of summary.json "links".
swarm_add_library(swarm_link_reports SOURCES link_reports.cpp DEPS swarm_link_metrics swarm_assignment)
swarm_add_library(swarm_in_process_run SOURCES in_process_run.cpp
  DEPS swarm_plant swarm_swarm_guidance swarm_run_outputs swarm_worker_pool)
# swarm-sim --progress-fd: JSON-lines progress for the launcher (no DDS).
swarm_add_library(swarm_sim_progress SOURCES progress.cpp PRIVATE_DEPS nlohmann_json::nlohmann_json)

# swarm-sim: the distributed plant process (needs the DDS middleware of middleware/).
if(SWARM_BUILD_DDS)
  # The Telemetry writer for monitors (swarm watch; docs/viewer.md).
  swarm_add_library(swarm_telemetry_writer SOURCES telemetry.cpp
    DEPS swarm_topics swarm_conversions swarm_run_metrics swarm_scenario)
  swarm_add_library(swarm_sim_app SOURCES swarm_sim_app.cpp swarm_sim_tick.cpp
    DEPS swarm_plant swarm_swarm_guidance swarm_run_outputs swarm_seats swarm_control_check
      swarm_distributed_summary swarm_link_reports swarm_telemetry_writer
      swarm_dds_node swarm_liveliness_keeper swarm_assignment_digest swarm_conversions
      swarm_scenario_yaml swarm_output_folder spdlog::spdlog)
  target_link_libraries(swarm_sim_app PUBLIC swarm_sim_progress)  # --progress-fd
  add_executable(swarm-sim swarm_sim_main.cpp)
  target_link_libraries(swarm-sim PRIVATE swarm_sim_app swarm_run_id swarm_transport_cli spdlog::spdlog)
  swarm_warnings(swarm-sim)
  set_target_properties(swarm-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  install(TARGETS swarm-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
