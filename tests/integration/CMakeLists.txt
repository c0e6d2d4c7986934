# Multi-process tests: real swarm-sim / swarm-agent processes over real Fast DDS, each test on
# its own domain (loopback only), every wait bounded, every child reaped. RUN_SERIAL: two
# swarms of up to 25 processes at once on CI's 2 cores starve each other's liveliness.
#
# DDS domains: SWARM_TEST_DOMAIN_BASE + an offset 0..24 per test, so that two build trees
# (the default and the asan preset: 1 and 22) run side by side without talking to each
# other — except the default tree's offsets 21..24 (domains 22..25), which are the asan
# tree's offsets 0..3: the two trees' suites run one after the other (tools/test.sh) or under
# the lock. Both spans stay inside 1..46: clear of domain 0 (a user's default), of the
# benchmarks' 43..99 (but for the asan tree's offsets 21..24 = 43..46; benchmarks run in the
# default tree only) and 150, and of Linux's ephemeral ports (domains 0..100, see
# ephemeral_port_warning). Offsets:
#   0-5 lockstep_equality (fig2 fig3 fig4 fig5 moving_targets swarm_24x4; obstacles_static 4,
#       obstacles_moving 5, mixed_limits 4, range_split 0, paper_fig5 with links 1: the
#       suite's cases run one after another)
#   6 kill/rejoin  7 sim killed  8 duplicate  9 never joined  10 lease flap  11 long stop
#   12 stalled tick  13 tick 0 waits  14 realtime held controls      (faults_test; 14 also
#       realtime_links_test)
#   15 wire_input  16 two swarms on one domain  17 custom_agent
#   18 network_hygiene (its own network namespace)  19 docker compose (own subnets)
#   20 process negatives (swarm-sim / swarm-agent refusing bad input)
#   21, 22 the live view (tests/viewer: live_browser_test, live_cli_test)
#   23 reserved: the secure swarm (DDS Security; not in the suite yet)
#   24 trust: a stranger speaking for the sim and for other UAVs (trust_test)
set(SWARM_TEST_DOMAIN_BASE 1 CACHE STRING
    "First DDS domain of the multi-process tests (the tests use BASE .. BASE + 24)")
if(NOT SWARM_TEST_DOMAIN_BASE MATCHES "^[0-9]+$" OR SWARM_TEST_DOMAIN_BASE GREATER 207)
  message(FATAL_ERROR "SWARM_TEST_DOMAIN_BASE must be 0..207 (domains up to BASE + 24 <= 231)")
endif()

add_library(swarm_test_support STATIC child_process.cpp swarm_test_support.cpp)
# Scratch folders: swarm_test_support_lib's per-tree test-tmp/ (each test a subfolder,
# removed when it passes). ChildProcess: swarm_process.
target_link_libraries(swarm_test_support PUBLIC swarm_in_process_run swarm_test_support_lib
  swarm_process GTest::gtest nlohmann_json::nlohmann_json)
target_include_directories(swarm_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(swarm_test_support PUBLIC SWARM_BIN_DIR="${PROJECT_BINARY_DIR}"
  SWARM_TEST_DOMAIN_BASE=${SWARM_TEST_DOMAIN_BASE})
swarm_warnings(swarm_test_support)

# The probe: a test's own participant that watches a run and can stand in for one agent.
add_library(swarm_test_probe STATIC swarm_probe.cpp)
target_link_libraries(swarm_test_probe PUBLIC swarm_dds_node swarm_idl)
target_include_directories(swarm_test_probe PUBLIC ${PROJECT_SOURCE_DIR})
swarm_warnings(swarm_test_probe)

function(swarm_add_integration_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE swarm_test_support GTest::gtest_main ${ARGN})
  add_dependencies(${name} swarm-sim swarm-agent)
  swarm_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS integration TIMEOUT 900 RUN_SERIAL TRUE)
endfunction()

swarm_add_integration_test(lockstep_equality_test)
swarm_add_integration_test(faults_test swarm_test_probe)
swarm_add_integration_test(wire_input_test swarm_test_probe)
swarm_add_integration_test(trust_test swarm_test_probe)
swarm_add_integration_test(custom_agent_test)
add_dependencies(custom_agent_test custom_agent)
swarm_add_integration_test(process_negatives_test)
swarm_add_integration_test(realtime_links_test)
