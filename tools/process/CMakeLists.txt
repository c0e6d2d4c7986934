# swarm_process: start, watch and reap child processes (the `swarm` launcher, bare_pattern,
# the integration tests). Linux only, no DDS. Part of the tools, not of the installed package.
add_library(swarm_process STATIC process.cpp)
target_include_directories(swarm_process PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(swarm_process PUBLIC cxx_std_20)
swarm_warnings(swarm_process)
