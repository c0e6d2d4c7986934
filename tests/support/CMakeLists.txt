# swarm_test_support_lib: the one test-support library (namespace swarm::testing) — CSV
# reading, value / trajectory / file comparisons, per-test temporary folders under this build
# tree, a bounded wait, and the independent recomputation of summary.json metrics from
# trajectory.csv. No DDS: any test may link it.
add_library(swarm_test_support_lib STATIC
  csv.cpp compare.cpp test_dir.cpp wait.cpp trajectory_metrics.cpp)
target_link_libraries(swarm_test_support_lib PUBLIC
  swarm_scenario swarm_target_motion GTest::gtest nlohmann_json::nlohmann_json)
target_include_directories(swarm_test_support_lib PUBLIC ${PROJECT_SOURCE_DIR})
# Per-build-tree root of the per-test folders (never a fixed folder in the system temp dir).
target_compile_definitions(swarm_test_support_lib PRIVATE
  SWARM_TEST_TMP_ROOT="${PROJECT_BINARY_DIR}/test-tmp")
swarm_warnings(swarm_test_support_lib)

swarm_add_test(test_support_test SOURCES test_support_test.cpp
  DEPS swarm_test_support_lib LABELS unit)
