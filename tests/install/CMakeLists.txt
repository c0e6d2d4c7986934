# `cmake --install` of this build into a scratch prefix, then agent/examples built out of tree
# against the installed package (find_package(dds_swarm)), and the example run with --help.
# Needs the DDS middleware (the example is an agent).
if(NOT SWARM_BUILD_DDS)
  return()
endif()

add_test(NAME install_and_build_example
  COMMAND ${CMAKE_COMMAND}
    -DCMAKE_EXE=${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/agent/examples
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_and_build_example
    -DGENERATOR=${CMAKE_GENERATOR}
    -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    # The same flags as this build: e.g. the asan preset's -fsanitize must reach the link.
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -P ${CMAKE_CURRENT_LIST_DIR}/install_and_build_example.cmake)
set_tests_properties(install_and_build_example PROPERTIES LABELS install TIMEOUT 300)
