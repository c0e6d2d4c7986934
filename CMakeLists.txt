cmake_minimum_required(VERSION 3.25)
project(dds_swarm VERSION 0.1.0 LANGUAGES CXX)

# dds-swarm: cooperative 3-D path planning (Schumacher et al., ACC 2006) as a distributed
# swarm over eProsima Fast DDS. See README.md for the layout and docs/ for the model.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SWARM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SWARM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SWARM_BUILD_DDS "Build the Fast DDS processes (swarm-sim, swarm-agent)" ON)
option(SWARM_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang only: preset fuzz)" OFF)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SwarmTargets)

# Every dependency comes from Debian packages; nothing is downloaded at configure time.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

if(SWARM_BUILD_DDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
endif()

# The model (no DDS) ...
add_subdirectory(allocator)
add_subdirectory(common)
add_subdirectory(scenarios)
# ... the middleware (the wire: transport, topics and QoS) and the processes ...
if(SWARM_BUILD_DDS)
  add_subdirectory(idl)
endif()
add_subdirectory(middleware)
if(SWARM_BUILD_DDS)
  add_subdirectory(agent)
endif()
add_subdirectory(sim)
add_subdirectory(viewer)  # the replay page (docs/viewer.md)
add_subdirectory(tools)
if(SWARM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(SWARM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# libFuzzer targets and their CTest smoke runs (label fuzz): docs/fuzzing.md.
if(SWARM_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(fuzz)
endif()

# Libraries, headers, IDL and the CMake package (find_package(dds_swarm)): see the file.
include(SwarmInstall)
