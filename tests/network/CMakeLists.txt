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
