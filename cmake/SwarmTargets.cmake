# swarm_add_library(NAME SOURCES ... [DEPS ...] [PRIVATE_DEPS ...])
# One library per header/source pair, with explicit dependencies (Drake style). Headers are
# included as "<folder>/<file>.hpp" from the source root.
# Each library is also named dds_swarm::NAME (what find_package(dds_swarm) gives a consumer,
# so agent/examples/ builds in and out of the tree alike) and is installed and exported by
# cmake/SwarmInstall.cmake (global property SWARM_LIBRARY_TARGETS).
function(swarm_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  add_library(swarm::${name} ALIAS ${name})
  add_library(dds_swarm::${name} ALIAS ${name})
  set_property(GLOBAL APPEND PROPERTY SWARM_LIBRARY_TARGETS ${name})
  # The headers need C++20 (std::span): consumers of the installed package get it too.
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/dds_swarm>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  swarm_warnings(${name})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# Warning-free with -Wall -Wextra -Wpedantic on our own code (generated code gets its own flags).
function(swarm_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(SWARM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# swarm_add_test(NAME SOURCES ... DEPS ... [LABELS ...] [SERIAL])
# SERIAL: every test of NAME runs alone (RUN_SERIAL), e.g. tests that bind DDS ports.
function(swarm_add_test name)
  cmake_parse_arguments(ARG "SERIAL" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  swarm_warnings(${name})
  set(serial)
  if(ARG_SERIAL)
    set(serial RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}" ${serial})
endfunction()
