# The model mathematics of MODEL.md: no DDS, no I/O beyond scenario loading.
swarm_add_library(swarm_vehicle_model SOURCES vehicle_model.cpp DEPS Eigen3::Eigen)
swarm_add_library(swarm_footprint_output SOURCES footprint_output.cpp DEPS Eigen3::Eigen)
swarm_add_library(swarm_rk4 SOURCES rk4.cpp DEPS swarm_vehicle_model)
# Obstacle geometry of MODEL.md §12 (the loader checks starts with it).
swarm_add_library(swarm_obstacle_geometry SOURCES obstacle_geometry.cpp DEPS Eigen3::Eigen)
# Vehicle limits of MODEL.md §11: the feasible input box and the state envelope.
swarm_add_library(swarm_vehicle_limits SOURCES vehicle_limits.cpp DEPS Eigen3::Eigen)
swarm_add_library(swarm_vehicle_step SOURCES vehicle_step.cpp DEPS swarm_rk4 swarm_vehicle_limits)
swarm_add_library(swarm_controller SOURCES controller.cpp DEPS swarm_footprint_output)
swarm_add_library(swarm_repulsion SOURCES repulsion.cpp DEPS Eigen3::Eigen)
swarm_add_library(swarm_neighbour_grid SOURCES neighbour_grid.cpp DEPS Eigen3::Eigen)
swarm_add_library(swarm_neighbour_candidates SOURCES neighbour_candidates.cpp DEPS Eigen3::Eigen)
swarm_add_library(swarm_target_motion SOURCES target_motion.cpp DEPS swarm_scenario)
# Obstacles and the controller inside the limits (MODEL.md §11, §12).
swarm_add_library(swarm_obstacles SOURCES obstacles.cpp DEPS swarm_target_motion swarm_repulsion swarm_obstacle_geometry)
swarm_add_library(swarm_envelope SOURCES envelope.cpp
  DEPS swarm_controller swarm_obstacles swarm_vehicle_limits swarm_vehicle_step)
swarm_add_library(swarm_guidance SOURCES guidance.cpp
  DEPS swarm_controller swarm_repulsion swarm_target_motion swarm_assignment swarm_scenario
       swarm_envelope)
swarm_add_library(swarm_next_row SOURCES next_row.cpp
  DEPS swarm_vehicle_step swarm_guidance swarm_footprint_output swarm_target_motion)
# Emulated links and the age rule (MODEL.md §9, §10), and what the summary reports of them.
swarm_add_library(swarm_links SOURCES links.cpp DEPS Eigen3::Eigen)
swarm_add_library(swarm_link_metrics SOURCES link_metrics.cpp
  DEPS swarm_links swarm_assignment nlohmann_json::nlohmann_json)
# Contiguous-chunk thread pool for per-vehicle work (deterministic for any thread count).
swarm_add_library(swarm_worker_pool SOURCES worker_pool.cpp DEPS Threads::Threads)
swarm_add_library(swarm_envelope_metrics SOURCES envelope_metrics.cpp
  DEPS swarm_obstacles swarm_vehicle_limits nlohmann_json::nlohmann_json)
swarm_add_library(swarm_run_metrics SOURCES run_metrics.cpp
  DEPS swarm_guidance swarm_link_metrics swarm_neighbour_grid swarm_worker_pool swarm_envelope_metrics
  nlohmann_json::nlohmann_json)
include(scenario.cmake)
# The default output folder out/<scenario name> and the safe-name rule (no I/O).
swarm_add_library(swarm_output_folder SOURCES output_folder.cpp DEPS swarm_scenario swarm_scenario_yaml)
