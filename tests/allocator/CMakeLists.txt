# Owned by the allocator.
swarm_add_test(assignment_test SOURCES assignment_test.cpp search_area_test.cpp
  DEPS swarm_assignment LABELS unit)
