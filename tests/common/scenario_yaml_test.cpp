// scenario_to_yaml round-trips every field exactly (ScenarioInfo carries it to the agents).
#include <gtest/gtest.h>

#include "common/scenario_params.hpp"
#include "common/scenario_yaml.hpp"
#include "tests/common/scenario_compare.hpp"

namespace swarm {
namespace {

using scenario_testing::expect_same_scenario;

TEST(ScenarioYaml, EveryBuiltinRoundTripsExactly) {
  for (const std::string& name : builtin_scenario_names()) {
    SCOPED_TRACE(name);
    const Scenario s = load_scenario(name);
    expect_same_scenario(s, parse_scenario(scenario_to_yaml(s), "roundtrip"));
  }
}

TEST(ScenarioYaml, OverridesAndAwkwardValuesRoundTrip) {
  const Scenario s = load_scenario(
      "paper_fig5", {{"kappa", "0.1"}, {"dt", "0.003"}, {"t_end", "0.9"}, {"K", "-1.1,0.1,0,0,-0.7,0,0,0,-2"},
                     {"psi", "0.3,-0.2,1e-3"}});
  Scenario t = s;
  t.description = "quote \" backslash \\ and a\nnewline";
  t.uavs[0].x = 1.0 / 3.0;
  expect_same_scenario(t, parse_scenario(scenario_to_yaml(t), "roundtrip"));
}

TEST(ScenarioYaml, LimitsAndObstaclesRoundTrip) {
  for (const char* name :
       {"far_targets", "obstacles_static", "obstacles_moving", "local_minimum", "mixed_limits"}) {
    const Scenario s = load_scenario(name, {{"limits.governor", "0.7"}});
    ASSERT_TRUE(s.params.limit_v_max.has_value()) << name;
    expect_same_scenario(s, parse_scenario(scenario_to_yaml(s), "roundtrip"));
  }
}

TEST(ScenarioYaml, AUavsOwnLimitsAreWrittenKeyByKey) {
  const Scenario s = load_scenario("mixed_limits");
  ASSERT_TRUE(s.uavs[3].limits.any());
  const std::string y = scenario_to_yaml(s);
  EXPECT_NE(y.find(", limits: {v_max: 12, omega_max: 0.5, u1_max: 4}}\n"), std::string::npos) << y;
  EXPECT_NE(y.find(", limits: {v_max: 12}}\n"), std::string::npos) << y;
  // Only the keys given: the rest still come from params.limits on the agent side too.
  const Scenario back = parse_scenario(y, "roundtrip");
  EXPECT_FALSE(back.uavs[3].limits.v_min.has_value());
  expect_same_scenario(s, back);
  // A --set of the default reaches the UAVs without their own value only.
  const Scenario set = parse_scenario(y, "roundtrip", {{"limits.omega_max", "0.7"}});
  EXPECT_EQ(*set.uavs[3].limits.omega_max, 0.5);
  EXPECT_EQ(*set.params.limit_omega_max, 0.7);
}

TEST(ScenarioYaml, WritesEveryParameterOfTheTable) {
  Scenario s = load_scenario("paper_fig5", {{"K", "-1,0,0,0,-1,0,0,0,-1"}});
  const std::string with_k = scenario_to_yaml(s);
  for (const std::string_view key : param_keys_under("")) {
    if (key == "limits") continue;  // all unset: the group is left out (below)
    EXPECT_NE(with_k.find("\n  " + std::string(key) + ": "), std::string::npos) << key;
  }
  EXPECT_EQ(with_k.find("limits"), std::string::npos) << "no limits: no limits group";
  EXPECT_EQ(with_k.find("obstacles:"), std::string::npos) << "no obstacles: no section";
  const std::string limited = scenario_to_yaml(load_scenario("paper_fig5", {{"limits.v_max", "30"}}));
  EXPECT_NE(limited.find("\n  limits: {v_max: 30}\n"), std::string::npos) << limited;
  EXPECT_NE(with_k.find("\n  D: {l: 120, w: 60}\n"), std::string::npos) << with_k;
  s.params.K.reset();  // an unset K is left out, so the reader falls back to -k2 I
  EXPECT_EQ(scenario_to_yaml(s).find("\n  K: "), std::string::npos);
}

}  // namespace
}  // namespace swarm
