# Installation and the CMake package of dds-swarm, included at the end of the top-level
# CMakeLists.txt (after every library exists). `cmake --install BUILD --prefix P` gives:
#   P/bin/                         swarm, swarm-sim, swarm-agent (their own install rules)
#   P/lib/libswarm_*.a             every swarm_add_library target and swarm_idl
#   P/include/dds_swarm/<folder>/  public headers of common/ allocator/ middleware/ agent/ sim/
#                                  scenarios/
#   P/include/dds_swarm/idl/       the fastddsgen-generated headers of swarm_msgs.idl
#   P/share/dds_swarm/idl/         swarm_msgs.idl
#   P/share/dds_swarm/examples/custom_agent/   the example agent's sources
#   P/lib/cmake/dds_swarm/         dds_swarmConfig.cmake (+ Version, Targets)
# so that a consumer does
#   find_package(dds_swarm REQUIRED)
#   target_link_libraries(my_agent PRIVATE dds_swarm::swarm_agent)
# and includes "agent/swarm_agent.hpp" as in the tree. Libraries are static by default; their
# private dependencies (yaml-cpp, CLI11) are then link dependencies of the consumer too, so
# the package config finds them (and every other dependency) with find_dependency().
include(CMakePackageConfigHelpers)

set(SWARM_INSTALL_INCLUDE_DIR ${CMAKE_INSTALL_INCLUDEDIR}/dds_swarm)
set(SWARM_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dds_swarm)
set(SWARM_INSTALL_IDL_DIR ${CMAKE_INSTALL_DATADIR}/dds_swarm/idl)

get_property(_swarm_libraries GLOBAL PROPERTY SWARM_LIBRARY_TARGETS)

if(TARGET swarm_idl)
  # swarm_idl is defined by idl/CMakeLists.txt with a build-tree include dir only.
  target_include_directories(swarm_idl SYSTEM PUBLIC
    $<INSTALL_INTERFACE:${SWARM_INSTALL_INCLUDE_DIR}>)
  if(NOT TARGET dds_swarm::swarm_idl)
    add_library(dds_swarm::swarm_idl ALIAS swarm_idl)
  endif()
  list(APPEND _swarm_libraries swarm_idl)

  get_target_property(_swarm_idl_sources swarm_idl SOURCES)
  list(FILTER _swarm_idl_sources INCLUDE REGEX "\\.h$")
  install(FILES ${_swarm_idl_sources} DESTINATION ${SWARM_INSTALL_INCLUDE_DIR}/idl)
  install(FILES ${PROJECT_SOURCE_DIR}/idl/swarm_msgs.idl DESTINATION ${SWARM_INSTALL_IDL_DIR})
endif()

install(TARGETS ${_swarm_libraries}
  EXPORT dds_swarmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Public headers, as "<folder>/<file>.hpp" under include/dds_swarm. *_internal.hpp stays in
# the tree (tests only), and so do the DDS headers of a build without DDS.
set(_swarm_header_folders allocator common sim scenarios middleware)
if(SWARM_BUILD_DDS)
  list(APPEND _swarm_header_folders agent)
  set(_swarm_no_dds_exclude)
else()
  set(_swarm_no_dds_exclude PATTERN swarm_sim_app.hpp EXCLUDE
    PATTERN participant.hpp EXCLUDE PATTERN topics.hpp EXCLUDE PATTERN dds_node.hpp EXCLUDE
    PATTERN liveliness_keeper.hpp EXCLUDE)
endif()
foreach(folder IN LISTS _swarm_header_folders)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/
    DESTINATION ${SWARM_INSTALL_INCLUDE_DIR}/${folder}
    FILES_MATCHING PATTERN "*.hpp"
    PATTERN "*_internal.hpp" EXCLUDE
    PATTERN "examples" EXCLUDE
    ${_swarm_no_dds_exclude})
endforeach()

if(SWARM_BUILD_DDS)
  install(FILES ${PROJECT_SOURCE_DIR}/agent/examples/CMakeLists.txt
                ${PROJECT_SOURCE_DIR}/agent/examples/custom_agent.cpp
    DESTINATION ${CMAKE_INSTALL_DATADIR}/dds_swarm/examples/custom_agent)
endif()

install(EXPORT dds_swarmTargets
  NAMESPACE dds_swarm::
  DESTINATION ${SWARM_INSTALL_CMAKE_DIR})

set(SWARM_PACKAGE_HAS_DDS ${SWARM_BUILD_DDS})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/dds_swarmConfig.cmake.in
  ${PROJECT_BINARY_DIR}/dds_swarmConfig.cmake
  INSTALL_DESTINATION ${SWARM_INSTALL_CMAKE_DIR}
  PATH_VARS SWARM_INSTALL_INCLUDE_DIR SWARM_INSTALL_IDL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dds_swarmConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dds_swarmConfig.cmake
              ${PROJECT_BINARY_DIR}/dds_swarmConfigVersion.cmake
  DESTINATION ${SWARM_INSTALL_CMAKE_DIR})
