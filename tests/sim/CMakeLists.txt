swarm_add_test(in_process_run_test SOURCES in_process_run_test.cpp DEPS swarm_in_process_run LABELS unit)
swarm_add_test(paper_scenarios_test SOURCES paper_scenarios_test.cpp DEPS swarm_in_process_run LABELS scenario)
swarm_add_test(seats_test SOURCES seats_test.cpp DEPS swarm_seats LABELS unit)
