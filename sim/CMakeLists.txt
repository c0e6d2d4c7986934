# The plant and the in-process simulator: built from the same common/ and allocator/ code that
# the distributed processes use.
swarm_add_library(swarm_plant SOURCES plant.cpp DEPS swarm_rk4 swarm_scenario)
swarm_add_library(swarm_swarm_guidance SOURCES swarm_guidance.cpp
  DEPS swarm_plant swarm_guidance swarm_neighbour_grid swarm_run_metrics)
swarm_add_library(swarm_run_outputs SOURCES run_outputs.cpp DEPS swarm_run_metrics)
swarm_add_library(swarm_in_process_run SOURCES in_process_run.cpp
  DEPS swarm_plant swarm_swarm_guidance swarm_run_outputs)
