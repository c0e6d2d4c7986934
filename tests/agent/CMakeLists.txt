swarm_add_test(agent_core_test SOURCES agent_core_test.cpp
  DEPS swarm_agent_core swarm_plant swarm_swarm_guidance LABELS unit)
