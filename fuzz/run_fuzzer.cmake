# CTest driver of one fuzz smoke run (fuzz/CMakeLists.txt): a fresh scratch corpus WORK,
# the seeds SEEDS, SECONDS of fuzzing; fails on any crash, leak, timeout or OOM.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}" "${ARTIFACTS}")
separate_arguments(extra UNIX_COMMAND "${EXTRA}")
execute_process(
  COMMAND "${FUZZER}" -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048
          -print_final_stats=1 -artifact_prefix=${ARTIFACTS}/ ${extra} "${WORK}" "${SEEDS}"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER} failed (exit ${rc}); reproducer in ${ARTIFACTS}/")
endif()
