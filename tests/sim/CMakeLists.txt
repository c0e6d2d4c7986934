swarm_add_test(in_process_run_test SOURCES in_process_run_test.cpp DEPS swarm_in_process_run swarm_test_support_lib LABELS unit)
swarm_add_test(paper_scenarios_test SOURCES paper_scenarios_test.cpp DEPS swarm_in_process_run swarm_test_support_lib LABELS scenario)
swarm_add_test(seats_test SOURCES seats_test.cpp DEPS swarm_seats LABELS unit)
swarm_add_test(control_check_test SOURCES control_check_test.cpp DEPS swarm_control_check LABELS unit)
swarm_add_test(distributed_summary_test SOURCES distributed_summary_test.cpp DEPS swarm_distributed_summary LABELS unit)
# The shipped limits / obstacle scenarios in process (MODEL.md §11-§12).
swarm_add_test(envelope_run_test SOURCES envelope_run_test.cpp DEPS swarm_in_process_run swarm_obstacles swarm_test_support_lib LABELS scenario)
swarm_add_test(uav_limits_test SOURCES uav_limits_test.cpp DEPS swarm_in_process_run swarm_test_support_lib LABELS unit)
swarm_add_test(link_reports_test SOURCES link_reports_test.cpp DEPS swarm_link_reports LABELS unit)
