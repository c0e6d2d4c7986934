# DDS Security (docs/security.md): key material and its checks (unit), and secure swarms of
# real processes (label security; under the lock: they bind the ports of their domain).
swarm_add_test(security_options_test SOURCES security_options_test.cpp
  DEPS swarm_keys swarm_security swarm_test_support_lib LABELS unit security)
# Real secure swarms (domain offsets 20 and 23: tests/integration/CMakeLists.txt).
add_executable(secure_swarm_test secure_swarm_test.cpp)
target_link_libraries(secure_swarm_test PRIVATE swarm_test_support swarm_dds_node swarm_idl swarm_keys
  GTest::gtest_main)
add_dependencies(secure_swarm_test swarm swarm-sim swarm-agent)
swarm_warnings(secure_swarm_test)
gtest_discover_tests(secure_swarm_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS "integration;security" TIMEOUT 900 RUN_SERIAL TRUE)
