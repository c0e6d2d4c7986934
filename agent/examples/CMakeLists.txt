# custom_agent: an agent with its own allocator and controller (custom_agent.cpp).
#
# Standalone, against an installed dds-swarm (`cmake --install`):
#   cmake -S agent/examples -B build-example -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-example
# Inside the dds-swarm tree (agent/CMakeLists.txt adds this folder) the same names are the
# in-tree targets: swarm_add_library defines dds_swarm::<lib> aliases, and custom_agent lands
# in the top-level build folder next to swarm-agent.
cmake_minimum_required(VERSION 3.25)
project(custom_agent LANGUAGES CXX)

if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  find_package(dds_swarm REQUIRED)
endif()

add_executable(custom_agent custom_agent.cpp)
target_link_libraries(custom_agent PRIVATE dds_swarm::swarm_agent dds_swarm::swarm_transport_cli)

if(PROJECT_IS_TOP_LEVEL)
  target_compile_options(custom_agent PRIVATE -Wall -Wextra -Wpedantic)
else()
  swarm_warnings(custom_agent)
  set_target_properties(custom_agent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${dds_swarm_BINARY_DIR})
endif()
