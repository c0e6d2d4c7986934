# Benchmarks (BENCHMARKS.md lists each figure with the command that reproduces it).
find_package(benchmark REQUIRED)
add_executable(in_process_bench in_process_bench.cpp)
target_link_libraries(in_process_bench PRIVATE swarm_plant swarm_swarm_guidance benchmark::benchmark)
swarm_warnings(in_process_bench)

# bare_pattern: the lockstep message pattern over bare Fast DDS, no computation (the baseline
# of the distributed benchmark; tools/bench_distributed.py runs it beside `swarm run`).
if(SWARM_BUILD_DDS)
  add_executable(bare_pattern bare_pattern.cpp)
  target_link_libraries(bare_pattern PRIVATE swarm_dds_node swarm_topics swarm_participant swarm_idl
    CLI11::CLI11)
  swarm_warnings(bare_pattern)
endif()
