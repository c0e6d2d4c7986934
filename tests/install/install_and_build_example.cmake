# Run by CTest (tests/install/CMakeLists.txt) as cmake -P with -D variables:
#   CMAKE_EXE, BUILD_DIR, EXAMPLE_DIR, WORK_DIR, GENERATOR, MAKE_PROGRAM, CXX_COMPILER,
#   BUILD_TYPE, CXX_FLAGS, EXE_LINKER_FLAGS
# 1. cmake --install BUILD_DIR --prefix WORK_DIR/prefix
# 2. the installed tree has the headers, generated IDL headers, the IDL and the package config
# 3. configure + build EXAMPLE_DIR in WORK_DIR/build with CMAKE_PREFIX_PATH=WORK_DIR/prefix,
#    and check that it found the installed package (not the build tree)
# 4. WORK_DIR/build/custom_agent --help exits 0 (creates no DDS participant)
# WORK_DIR is wiped first, and removed again when everything passed.
cmake_minimum_required(VERSION 3.25)

foreach(var CMAKE_EXE BUILD_DIR EXAMPLE_DIR WORK_DIR GENERATOR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "install_and_build_example: -D${var}=... is required")
  endif()
endforeach()

set(prefix ${WORK_DIR}/prefix)
set(build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run step)
  message(STATUS "[${step}] ${ARGN}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "[${step}] failed (exit ${rc}):\n${out}\n(kept ${WORK_DIR})")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

# 1. Install.
run(install ${CMAKE_EXE} --install ${BUILD_DIR} --prefix ${prefix})

# 2. What a consumer relies on.
file(GLOB_RECURSE config_files "${prefix}/*/dds_swarmConfig.cmake")
if(NOT config_files)
  message(FATAL_ERROR "no dds_swarmConfig.cmake under ${prefix}")
endif()
foreach(f
    include/dds_swarm/agent/swarm_agent.hpp
    include/dds_swarm/agent/agent_core.hpp
    include/dds_swarm/common/guidance.hpp
    include/dds_swarm/allocator/assignment.hpp
    include/dds_swarm/allocator/assignment_digest.hpp
    include/dds_swarm/middleware/participant.hpp
    include/dds_swarm/middleware/topics.hpp
    include/dds_swarm/middleware/topic_table.hpp
    include/dds_swarm/middleware/transport_options.hpp
    include/dds_swarm/middleware/transport_cli.hpp
    include/dds_swarm/sim/plant.hpp
    include/dds_swarm/idl/swarm_msgs.h
    include/dds_swarm/idl/swarm_msgsPubSubTypes.h
    share/dds_swarm/idl/swarm_msgs.idl)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
if(EXISTS ${prefix}/include/dds_swarm/allocator/assignment_internal.hpp)
  message(FATAL_ERROR "an internal header was installed: allocator/assignment_internal.hpp")
endif()

# 3. The example, out of tree, against the installed package only.
set(configure_args -S ${EXAMPLE_DIR} -B ${build} -G ${GENERATOR}
  -DCMAKE_PREFIX_PATH=${prefix}
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
foreach(pair MAKE_PROGRAM:CMAKE_MAKE_PROGRAM CXX_COMPILER:CMAKE_CXX_COMPILER
             BUILD_TYPE:CMAKE_BUILD_TYPE CXX_FLAGS:CMAKE_CXX_FLAGS
             EXE_LINKER_FLAGS:CMAKE_EXE_LINKER_FLAGS)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 from)
  list(GET pair 1 to)
  if(DEFINED ${from} AND NOT "${${from}}" STREQUAL "")
    list(APPEND configure_args "-D${to}=${${from}}")
  endif()
endforeach()
run(configure ${CMAKE_EXE} ${configure_args})
run(build ${CMAKE_EXE} --build ${build})

file(STRINGS ${build}/CMakeCache.txt found_dir REGEX "^dds_swarm_DIR:")
string(REGEX REPLACE "^dds_swarm_DIR:[A-Z]+=" "" found_dir "${found_dir}")
file(REAL_PATH "${prefix}" real_prefix)
file(REAL_PATH "${found_dir}" real_found_dir)
string(FIND "${real_found_dir}/" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "the example found dds_swarm in '${found_dir}', not under ${prefix}")
endif()

# 4. The binary exists and parses its arguments.
set(exe ${build}/custom_agent)
if(NOT EXISTS ${exe})
  message(FATAL_ERROR "not built: ${exe}")
endif()
run(help ${exe} --help)
foreach(option --id --domain --u-limit)
  string(FIND "${last_output}" "${option}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "custom_agent --help does not mention ${option}:\n${last_output}")
  endif()
endforeach()

file(REMOVE_RECURSE ${WORK_DIR})
message(STATUS "install_and_build_example: ok (dds_swarm from ${found_dir})")
