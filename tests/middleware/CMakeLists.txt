swarm_add_test(conversions_test SOURCES conversions_test.cpp DEPS swarm_conversions LABELS unit)
