swarm_add_test(vehicle_model_test SOURCES vehicle_model_test.cpp footprint_output_test.cpp
  DEPS swarm_vehicle_model swarm_footprint_output swarm_rk4 LABELS unit)
swarm_add_test(controller_test SOURCES controller_test.cpp
  DEPS swarm_controller swarm_rk4 swarm_vehicle_model LABELS unit)
swarm_add_test(repulsion_test SOURCES repulsion_test.cpp
  DEPS swarm_repulsion swarm_neighbour_grid swarm_neighbour_candidates swarm_footprint_output LABELS unit)
swarm_add_test(target_motion_test SOURCES target_motion_test.cpp DEPS swarm_target_motion LABELS unit)
# summary.json's metrics against hand-worked ticks, the closest pair against brute force.
swarm_add_test(run_metrics_test SOURCES run_metrics_test.cpp DEPS swarm_run_metrics LABELS unit)
include(scenario_tests.cmake)
swarm_add_test(output_folder_test SOURCES output_folder_test.cpp DEPS swarm_output_folder swarm_test_support_lib
  LABELS unit)
# Vehicle limits and obstacles (MODEL.md §11-§12): property tests of the law and the barrier.
swarm_add_test(envelope_test SOURCES envelope_test.cpp
  DEPS swarm_envelope swarm_obstacles swarm_target_motion LABELS unit)
swarm_add_test(envelope_loader_test SOURCES envelope_loader_test.cpp DEPS swarm_scenario swarm_vehicle_limits LABELS unit)
