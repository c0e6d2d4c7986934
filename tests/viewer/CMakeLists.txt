# The replay page (docs/viewer.md).
#   replay_test            unit (label unit): the data writer (decimation rule, bad / missing / truncated
#                          run folders, page rendering, atomic write).
#   replay_browser_test    viewer: paper_fig5's replay.html in headless chromium (installs
#                          chromium + chromedriver + python3-selenium through
#                          tools/install_deps.sh --viewer; skipped loudly if it cannot).
#   view_cli_test          viewer: `swarm view` / `swarm run --no-replay` exit codes and messages.
swarm_add_test(replay_test SOURCES replay_test.cpp
  DEPS swarm_replay swarm_in_process_run swarm_test_support_lib LABELS unit)

find_program(SWARM_BASH bash REQUIRED)
add_test(NAME replay_browser_test
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/replay_browser_test.sh ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE:swarm> ${CMAKE_CURRENT_BINARY_DIR}/replay_browser)
set_tests_properties(replay_browser_test PROPERTIES LABELS viewer SKIP_RETURN_CODE 77 TIMEOUT 600)

add_test(NAME view_cli_test
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/view_cli_test.sh $<TARGET_FILE:swarm>
          ${CMAKE_CURRENT_BINARY_DIR}/view_cli)
set_tests_properties(view_cli_test PROPERTIES LABELS viewer TIMEOUT 300)
