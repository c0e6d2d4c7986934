# libFuzzer targets (docs/fuzzing.md). Only with clang: configure the separate tree of the
# `fuzz` preset (build-fuzz/, ASan + UBSan, every library built with
# -fsanitize=fuzzer-no-link), then `cmake --build --preset fuzz` builds the target `fuzzers`
# (the drivers and only the libraries they need) and `ctest --preset fuzz` runs each driver
# for a short time from its corpus (label fuzz).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SWARM_BUILD_FUZZERS needs clang (libFuzzer): cmake --preset fuzz")
endif()
if(NOT SWARM_BUILD_DDS)
  message(FATAL_ERROR "SWARM_BUILD_FUZZERS needs SWARM_BUILD_DDS (the wire fuzzer reads the IDL types)")
endif()

set(SWARM_FUZZ_SECONDS 20 CACHE STRING "Seconds each CTest fuzz smoke run lasts (-max_total_time)")

add_custom_target(fuzzers)

# swarm_add_fuzzer(NAME SOURCES ... DEPS ... [DICT file])
# A libFuzzer driver NAME (-fsanitize=fuzzer) and its CTest smoke run `fuzz_NAME`: the seed
# corpus fuzz/corpus/NAME/ (read, never written) plus a scratch corpus in the build tree;
# crash / leak / timeout reproducers land in build-fuzz/fuzz/artifacts/NAME/.
function(swarm_add_fuzzer name)
  cmake_parse_arguments(ARG "" "DICT" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  swarm_warnings(${name})
  add_dependencies(fuzzers ${name})
  set(dict_args)
  if(ARG_DICT)
    set(dict_args -dict=${CMAKE_CURRENT_SOURCE_DIR}/${ARG_DICT})
  endif()
  add_test(NAME fuzz_${name}
    COMMAND ${CMAKE_COMMAND}
      -DFUZZER=$<TARGET_FILE:${name}>
      -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${name}
      -DARTIFACTS=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}
      -DSECONDS=${SWARM_FUZZ_SECONDS}
      "-DEXTRA=${dict_args}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

swarm_add_fuzzer(fuzz_scenario SOURCES fuzz_scenario.cpp
  DEPS swarm_scenario swarm_scenario_yaml DICT scenario.dict)
swarm_add_fuzzer(fuzz_wire SOURCES fuzz_wire.cpp wire_types.cpp
  DEPS swarm_idl swarm_conversions swarm_inbox swarm_scenario)

# The generator of the wire seed corpus (fuzz/corpus/fuzz_wire/*.cdr): a plain program.
#   cmake --build build-fuzz --target fuzz_wire_corpus
# rewrites them from make_wire_corpus.cpp.
add_executable(make_wire_corpus make_wire_corpus.cpp wire_types.cpp)
target_link_libraries(make_wire_corpus PRIVATE swarm_idl swarm_scenario swarm_scenario_yaml)
target_include_directories(make_wire_corpus PRIVATE ${PROJECT_SOURCE_DIR})
swarm_warnings(make_wire_corpus)
add_custom_target(fuzz_wire_corpus
  COMMAND make_wire_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/fuzz_wire
  COMMENT "Writing the wire seed corpus fuzz/corpus/fuzz_wire/"
  VERBATIM)
