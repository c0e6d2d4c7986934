# Owned by the scenario loader. Included from tests/common/CMakeLists.txt.
swarm_add_test(scenario_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/scenario_test.cpp
  DEPS swarm_scenario swarm_test_support_lib LABELS unit)
# The test compares the embedded builtins with the files on disk in scenarios/.
cmake_path(SET _swarm_scenario_dir NORMALIZE "${CMAKE_CURRENT_LIST_DIR}/../../scenarios")
target_compile_definitions(scenario_test PRIVATE "SWARM_SCENARIO_DIR=\"${_swarm_scenario_dir}\"")
swarm_add_test(scenario_yaml_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/scenario_yaml_test.cpp
  DEPS swarm_scenario_yaml LABELS unit)
# The reference table in docs/scenarios.md must be the rendered parameter table.
cmake_path(SET _swarm_scenarios_md NORMALIZE "${CMAKE_CURRENT_LIST_DIR}/../../docs/scenarios.md")
target_compile_definitions(scenario_test PRIVATE "SWARM_DOCS_SCENARIOS_MD=\"${_swarm_scenarios_md}\"")
