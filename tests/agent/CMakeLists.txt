swarm_add_test(agent_core_test SOURCES agent_core_test.cpp
  DEPS swarm_agent_core swarm_plant swarm_swarm_guidance LABELS unit)
swarm_add_test(pose_recipients_test SOURCES pose_recipients_test.cpp
  DEPS swarm_pose_recipients LABELS unit)
swarm_add_test(pose_addressing_test SOURCES pose_addressing_test.cpp
  DEPS swarm_pose_addressing swarm_plant swarm_swarm_guidance LABELS unit)
swarm_add_test(duplicate_check_test SOURCES duplicate_check_test.cpp
  DEPS swarm_duplicate_check LABELS unit)
swarm_add_test(tick_window_test SOURCES tick_window_test.cpp
  DEPS swarm_tick_window LABELS unit)
swarm_add_test(inbox_test SOURCES inbox_test.cpp DEPS swarm_inbox LABELS unit)
swarm_add_test(age_rule_test SOURCES age_rule_test.cpp DEPS swarm_age_rule LABELS unit)
swarm_add_test(sim_trust_test SOURCES sim_trust_test.cpp DEPS swarm_sim_trust LABELS unit)
swarm_add_test(link_filter_test SOURCES link_filter_test.cpp
  DEPS swarm_link_filter swarm_swarm_guidance swarm_scenario LABELS unit)
