# The replay page (docs/viewer.md).
#   replay_test            unit (label unit): the data writer (decimation rule, bad / missing / truncated
#                          run folders, page rendering, atomic write).
#   replay_browser_test    viewer: paper_fig5's replay.html in headless chromium (installs
#                          chromium + chromedriver + python3-selenium through
#                          tools/install_deps.sh --viewer; skipped loudly if it cannot).
#   view_cli_test          viewer: `swarm view` / `swarm run --no-replay` exit codes and messages.
#   live_run_test          unit: the live view's frames, events, poll answer and HTTP server.
swarm_add_test(replay_test SOURCES replay_test.cpp
  DEPS swarm_replay swarm_in_process_run swarm_test_support_lib LABELS unit)
swarm_add_test(live_run_test SOURCES live_run_test.cpp DEPS swarm_live LABELS unit)

find_program(SWARM_BASH bash REQUIRED)
add_test(NAME replay_browser_test
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/replay_browser_test.sh ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE:swarm> ${CMAKE_CURRENT_BINARY_DIR}/replay_browser)
set_tests_properties(replay_browser_test PROPERTIES LABELS viewer SKIP_RETURN_CODE 77 TIMEOUT 600)

add_test(NAME view_cli_test
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/view_cli_test.sh $<TARGET_FILE:swarm>
          ${CMAKE_CURRENT_BINARY_DIR}/view_cli)
set_tests_properties(view_cli_test PROPERTIES LABELS viewer TIMEOUT 300)

# The live view (multi-process: real swarms on their own domains, run under the shared lock):
#   live_browser_test   viewer: swarm run --view (lockstep, two browsers, one closed mid-run,
#                       outputs equal to a run without it) and swarm watch of a realtime run.
#   live_cli_test       viewer: an empty domain, a port in use, --view refusals; loopback only
#                       under netsandbox (/work/shared/tools/netsandbox or SWARM_NETSANDBOX).
# Domains: SWARM_TEST_DOMAIN_BASE + 21 and + 22 (the offset table in tests/integration, whose
# cache variable is declared here too: this folder is configured first).
if(SWARM_BUILD_DDS)
  set(SWARM_TEST_DOMAIN_BASE 1 CACHE STRING
      "First DDS domain of the multi-process tests (the tests use BASE .. BASE + 24)")
  math(EXPR _live_domain_a "${SWARM_TEST_DOMAIN_BASE} + 21")
  math(EXPR _live_domain_b "${SWARM_TEST_DOMAIN_BASE} + 22")
  add_test(NAME live_browser_test
    COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/live_browser_test.sh ${PROJECT_SOURCE_DIR}
            $<TARGET_FILE:swarm> ${CMAKE_CURRENT_BINARY_DIR}/live_browser ${_live_domain_a} ${_live_domain_b})
  set_tests_properties(live_browser_test PROPERTIES LABELS viewer SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL ON)
  set(SWARM_NETSANDBOX "/work/shared/tools/netsandbox" CACHE FILEPATH "netsandbox script (live_cli_test)")
  add_test(NAME live_cli_test
    COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/live_cli_test.sh $<TARGET_FILE:swarm>
            ${CMAKE_CURRENT_BINARY_DIR}/live_cli ${_live_domain_a} ${SWARM_NETSANDBOX})
  set_tests_properties(live_cli_test PROPERTIES LABELS viewer SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL ON)
endif()
