# Owned by the scenario loader (common/scenario*.*). Builtin scenario texts come from scenarios/
# (target swarm_builtin_scenarios, generated from scenarios/*.yaml at build time).
swarm_add_library(swarm_scenario SOURCES ${CMAKE_CURRENT_LIST_DIR}/scenario.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scenario_params.cpp ${CMAKE_CURRENT_LIST_DIR}/scenario_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scenario_overrides.cpp
  DEPS swarm_assignment swarm_links Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp swarm_builtin_scenarios swarm_vehicle_limits swarm_obstacle_geometry)
swarm_add_library(swarm_scenario_yaml SOURCES scenario_yaml.cpp DEPS swarm_scenario swarm_vehicle_limits)
