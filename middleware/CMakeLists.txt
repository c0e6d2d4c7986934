# msgs <-> model conversions used by swarm-sim and SwarmAgent (no validation, no endpoints).
swarm_add_library(swarm_conversions SOURCES conversions.cpp
  DEPS swarm_idl swarm_topics swarm_inbox swarm_duplicate_check swarm_scenario swarm_scenario_yaml)
