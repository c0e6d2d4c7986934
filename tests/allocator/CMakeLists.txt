# Owned by the allocator.
swarm_add_test(assignment_test SOURCES assignment_test.cpp search_area_test.cpp
  DEPS swarm_assignment LABELS unit)
# The sparse table (MODEL.md §5.1): lemma tests on random tables, and the publication rule
# stepped through the in-process model on shipped and bench scenarios.
swarm_add_test(sparse_table_test SOURCES sparse_table_test.cpp
  DEPS swarm_sparse_table swarm_next_row swarm_swarm_guidance swarm_scenario LABELS unit)
target_compile_definitions(sparse_table_test PRIVATE
  SWARM_BENCH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/bench/scenarios")
