# Benchmarks (BENCHMARKS.md lists each figure with the command that reproduces it).
find_package(benchmark REQUIRED)
add_executable(in_process_bench in_process_bench.cpp)
target_link_libraries(in_process_bench PRIVATE swarm_plant swarm_swarm_guidance benchmark::benchmark)
swarm_warnings(in_process_bench)
