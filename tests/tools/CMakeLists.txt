# Smoke tests of tools/plot_run.py (Debian's /usr/bin/python3 with python3-matplotlib).
# Both are skipped (exit code 77) when that Python cannot import matplotlib.
# The same Python `swarm run --plot` / `swarm plot` use (tools/swarm/commands.cpp).
if(EXISTS /usr/bin/python3)
  set(SWARM_PLOT_PYTHON /usr/bin/python3)
else()
  set(SWARM_PLOT_PYTHON python3)
endif()
find_program(SWARM_BASH bash REQUIRED)

# `swarm run --plot` draws the four PNGs of a short paper_fig5 run (and no limits.png).
add_test(NAME plot_run_smoke
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/plot_run_smoke.sh smoke
          ${SWARM_PLOT_PYTHON} $<TARGET_FILE:swarm> ${CMAKE_CURRENT_BINARY_DIR}/plot_smoke)
set_tests_properties(plot_run_smoke PROPERTIES LABELS tools SKIP_RETURN_CODE 77 TIMEOUT 300)

# Obstacle scenarios (obstacles_static, obstacles_moving) with vehicle limits: the plots
# with the obstacles drawn and limits.png; a run without limits in the same folder removes
# that limits.png; --no-replay (no m, J to read) still draws limits.png.
add_test(NAME plot_run_envelope
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/plot_run_smoke.sh envelope
          ${SWARM_PLOT_PYTHON} $<TARGET_FILE:swarm> ${CMAKE_CURRENT_BINARY_DIR}/plot_envelope)
set_tests_properties(plot_run_envelope PROPERTIES LABELS tools SKIP_RETURN_CODE 77 TIMEOUT 300)

# Missing or malformed run outputs: exit code 2 and no PNG written.
add_test(NAME plot_run_bad_input
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/plot_run_smoke.sh bad_input
          ${SWARM_PLOT_PYTHON} ${PROJECT_SOURCE_DIR}/tools/plot_run.py
          ${CMAKE_CURRENT_BINARY_DIR}/plot_bad_input)
set_tests_properties(plot_run_bad_input PROPERTIES LABELS tools SKIP_RETURN_CODE 77 TIMEOUT 120)

# The swarm command's exit codes, error messages and bad-input handling.
add_test(NAME swarm_cli
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/swarm_cli_test.sh $<TARGET_FILE:swarm>
          ${CMAKE_CURRENT_BINARY_DIR}/swarm_cli)
set_tests_properties(swarm_cli PROPERTIES LABELS tools TIMEOUT 120)

# The local launcher of `swarm run` (no --in-process), against fake swarm-sim / swarm-agent
# scripts (SWARM_BIN_DIR): logs, forwarding, agent deaths, sim death, SIGTERM/SIGINT/SIGKILL
# of the launcher, no process left behind. Takes about 30 s (5 s grace periods).
add_test(NAME swarm_launcher
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/launcher_test.sh $<TARGET_FILE:swarm>
          ${CMAKE_CURRENT_BINARY_DIR}/launcher)
set_tests_properties(swarm_launcher PROPERTIES LABELS "tools;integration" TIMEOUT 240)

# `swarm compose`: the generated Docker Compose file parsed back with yaml-cpp (N = 1..60
# services on an internal network, unique addresses, static peers), and the command's
# errors and exit codes. Needs no Docker.
swarm_add_test(compose_test SOURCES compose_test.cpp DEPS swarm_compose yaml-cpp swarm_test_support_lib
  LABELS "unit;tools")
# The `swarm compose` command itself (the binary): output, errors, exit codes, -o.
swarm_add_test(compose_command_test SOURCES compose_command_test.cpp DEPS yaml-cpp swarm_test_support_lib
  LABELS "unit;tools")
target_compile_definitions(compose_command_test PRIVATE SWARM_EXECUTABLE="$<TARGET_FILE:swarm>")
add_dependencies(compose_command_test swarm)

# swarm::process (tools/process): spawn, exit statuses and signals, log capture, the passed
# descriptor, terminate-then-kill. Starts only /bin/sh, /bin/true, /bin/false, /bin/sleep.
swarm_add_test(process_test SOURCES process_test.cpp DEPS swarm_process swarm_test_support_lib
  LABELS "unit;tools")

# swarm-sim's JSON-lines progress (sim/progress.hpp), written to a pipe and parsed back.
swarm_add_test(progress_test SOURCES progress_test.cpp DEPS swarm_sim_progress LABELS "unit;tools")

# Hostile scenario names (shell metacharacters, "..", absolute paths) and folder names with
# quotes: refused without --out (exit 2 naming the key), nothing runs, nothing is written
# elsewhere; `swarm run --plot` / `swarm plot` spawn the plot script without a shell.
# In-process runs only (no DDS).
add_test(NAME hostile_names
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_names_test.sh $<TARGET_FILE:swarm>
          ${CMAKE_CURRENT_BINARY_DIR}/hostile_names ${SWARM_PLOT_PYTHON})
set_tests_properties(hostile_names PROPERTIES LABELS tools TIMEOUT 300)
