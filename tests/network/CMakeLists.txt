# Network hygiene: a default swarm (swarm-sim + 3 swarm-agent, no --dds-* option) run in a
# private network namespace with a fake uplink and default route must put zero packets on
# that uplink. Needs root, unshare, ip and tcpdump; skipped (exit 77) otherwise.
# Include from tests/CMakeLists.txt inside if(SWARM_BUILD_DDS): it needs swarm-sim/-agent.
find_program(SWARM_BASH bash REQUIRED)

math(EXPR _hygiene_domain "${SWARM_TEST_DOMAIN_BASE} + 18")  # offset table: tests/integration
add_test(NAME network_hygiene
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/network_hygiene.sh
          $<TARGET_FILE_DIR:swarm-sim> ${CMAKE_CURRENT_BINARY_DIR}/network_hygiene ${_hygiene_domain})
set_tests_properties(network_hygiene PROPERTIES
  LABELS "integration;network"
  TIMEOUT 240
  SKIP_RETURN_CODE 77
  RUN_SERIAL TRUE)

# Real datagram loss (loss_netns.sh: a private network + PID namespace, nftables dropping a
# random fraction of the UDP datagrams received): lockstep 5 % = lossless byte for byte,
# realtime 10 % without fault or collision. Needs root and nft: GTEST_SKIP otherwise.
add_executable(loss_test loss_test.cpp)
target_link_libraries(loss_test PRIVATE swarm_test_support GTest::gtest_main)
target_compile_definitions(loss_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(loss_test swarm swarm-sim swarm-agent)
swarm_warnings(loss_test)
gtest_discover_tests(loss_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS "integration;network" TIMEOUT 900 RUN_SERIAL TRUE)
