# Benchmarks (BENCHMARKS.md lists each figure with the command that reproduces it).
find_package(benchmark REQUIRED)
add_executable(in_process_bench in_process_bench.cpp)
target_link_libraries(in_process_bench PRIVATE swarm_in_process_run benchmark::benchmark)
swarm_warnings(in_process_bench)

# bare_pattern: the lockstep message pattern over bare Fast DDS, no computation (the baseline
# of the distributed benchmark; tools/bench_distributed.py runs it beside `swarm run`).
if(SWARM_BUILD_DDS)
  # A scenario's lockstep pose traffic, precomputed (bare_pattern run --scenario replays it).
  # Bench-only: not installed.
  add_library(swarm_bench_pose_schedule STATIC pose_schedule.cpp)
  target_link_libraries(swarm_bench_pose_schedule PUBLIC swarm_pose_addressing swarm_agent_core
    swarm_plant swarm_swarm_guidance swarm_scenario)
  swarm_warnings(swarm_bench_pose_schedule)
  # bare_pattern/bare_pattern.hpp: the roles, one file each; `run` supervises on swarm_process.
  add_executable(bare_pattern bare_pattern/main.cpp bare_pattern/common.cpp bare_pattern/sim_role.cpp
    bare_pattern/agent_role.cpp bare_pattern/run_role.cpp)
  target_include_directories(bare_pattern PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(bare_pattern PRIVATE swarm_bench_pose_schedule swarm_process swarm_dds_node
    swarm_topics swarm_liveliness_keeper swarm_participant swarm_idl CLI11::CLI11)
  swarm_warnings(bare_pattern)
endif()
