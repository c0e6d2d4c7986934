# Issue 14, model side: the failsafe law, the link model and age rule, link metrics, and the
# in-process path with emulated links.
swarm_add_test(failsafe_test SOURCES failsafe_test.cpp
  DEPS swarm_failsafe swarm_plant swarm_swarm_guidance swarm_run_metrics LABELS unit)
swarm_add_test(links_test SOURCES links_test.cpp link_metrics_test.cpp
  DEPS swarm_links swarm_link_metrics LABELS unit)
swarm_add_test(linked_run_test SOURCES linked_run_test.cpp
  DEPS swarm_in_process_run swarm_test_support_lib LABELS unit)
swarm_add_test(links_loader_test SOURCES links_loader_test.cpp
  DEPS swarm_scenario swarm_scenario_yaml LABELS unit)
swarm_add_test(range_split_test SOURCES range_split_test.cpp
  DEPS swarm_in_process_run swarm_test_support_lib LABELS scenario)
