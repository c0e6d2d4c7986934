# Smoke test of the benchmark programs (they are tools, not tests): the bare Fast DDS pattern
# runs N = 3 for a few ticks and prints sane numbers; bad arguments exit 2. Own DDS domain 25
# (tools/bench_distributed.py uses 43..99); RUN_SERIAL like the other multi-process tests.
find_program(SWARM_BASH bash REQUIRED)
if(EXISTS /usr/bin/python3)
  set(SWARM_BENCH_PYTHON /usr/bin/python3)
else()
  set(SWARM_BENCH_PYTHON python3)
endif()
add_test(NAME bare_pattern_smoke
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/bare_pattern_smoke.sh
          $<TARGET_FILE:bare_pattern> ${SWARM_BENCH_PYTHON} 25
          ${PROJECT_SOURCE_DIR}/bench/scenarios/lattice_3.yaml)
set_tests_properties(bare_pattern_smoke PROPERTIES LABELS "bench;integration" TIMEOUT 180
  RUN_SERIAL TRUE)

# The pose schedule bare_pattern --scenario replays (unit test, no DDS).
if(TARGET swarm_bench_pose_schedule)
  swarm_add_test(pose_schedule_test SOURCES pose_schedule_test.cpp
    DEPS swarm_bench_pose_schedule LABELS unit)
endif()
