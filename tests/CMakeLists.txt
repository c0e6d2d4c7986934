# Labels say what a test is (select with `ctest -L`):
#   unit        one component checked in the test's own process, no swarm-sim / swarm-agent;
#               seconds.
#   scenario    whole shipped scenarios run in process, checked against README's figures and
#               against an independent recomputation of summary.json from trajectory.csv.
#   tools       the command-line tools (swarm, plot_run.py) as a user runs them.
#   integration real swarm-sim / swarm-agent processes over Fast DDS (run under the lock).
#   network, docker, bench: see their folders.
# Test files go in tests/support/ (swarm_test_support_lib) when more than one test needs them.
add_subdirectory(support)
add_subdirectory(common)
add_subdirectory(allocator)
add_subdirectory(sim)
add_subdirectory(links)
add_subdirectory(tools)
add_subdirectory(viewer)
if(SWARM_BUILD_DDS)
  add_subdirectory(middleware)
endif()
if(SWARM_BUILD_DDS)
  add_subdirectory(agent)
endif()
if(SWARM_BUILD_DDS)
  add_subdirectory(integration)
  add_subdirectory(network)
  add_subdirectory(docker)
  if(SWARM_BUILD_BENCHMARKS)
    add_subdirectory(bench)
  endif()
endif()
add_subdirectory(install)
