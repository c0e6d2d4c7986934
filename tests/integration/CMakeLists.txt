# Multi-process tests: real swarm-sim / swarm-agent processes over real Fast DDS, each test on
# its own domain (loopback only), every wait bounded, every child reaped. RUN_SERIAL: two
# swarms of up to 25 processes at once on CI's 2 cores starve each other's liveliness.
add_library(swarm_test_support STATIC child_process.cpp swarm_test_support.cpp)
target_link_libraries(swarm_test_support PUBLIC swarm_in_process_run swarm_process GTest::gtest
  nlohmann_json::nlohmann_json)
target_include_directories(swarm_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(swarm_test_support PUBLIC SWARM_BIN_DIR="${PROJECT_BINARY_DIR}")
swarm_warnings(swarm_test_support)

function(swarm_add_integration_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE swarm_test_support GTest::gtest_main ${ARGN})
  add_dependencies(${name} swarm-sim swarm-agent)
  swarm_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS integration TIMEOUT 900 RUN_SERIAL TRUE)
endfunction()

swarm_add_integration_test(lockstep_equality_test)
swarm_add_integration_test(faults_test swarm_dds_node swarm_idl)
swarm_add_integration_test(wire_input_test swarm_dds_node swarm_idl)
swarm_add_integration_test(custom_agent_test)
add_dependencies(custom_agent_test custom_agent)
