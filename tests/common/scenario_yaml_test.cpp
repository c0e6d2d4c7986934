// scenario_to_yaml round-trips every field exactly (ScenarioInfo carries it to the agents).
#include <gtest/gtest.h>

#include "common/scenario_yaml.hpp"

namespace swarm {
namespace {

void expect_identical(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  const ScenarioParams &p = a.params, &q = b.params;
  for (auto [x, y] : {std::pair{p.m, q.m}, {p.J, q.J}, {p.phi_deg, q.phi_deg}, {p.k1, q.k1},
                      {p.k2, q.k2}, {p.kappa, q.kappa}, {p.rs, q.rs}, {p.S, q.S}, {p.dt, q.dt},
                      {p.t_end, q.t_end}, {p.altitude, q.altitude}, {p.D_l, q.D_l}, {p.D_w, q.D_w},
                      {p.collision_radius, q.collision_radius}, {p.rz_min, q.rz_min},
                      {p.converge_tol, q.converge_tol}}) {
    EXPECT_EQ(x, y);
  }
  EXPECT_EQ(p.psi, q.psi);
  EXPECT_EQ(p.repulsion, q.repulsion);
  EXPECT_EQ(p.psi_mode, q.psi_mode);
  EXPECT_EQ(p.assignment, q.assignment);
  EXPECT_EQ(p.K.has_value(), q.K.has_value());
  if (p.K && q.K) {
    EXPECT_EQ(*p.K, *q.K);
  }
  ASSERT_EQ(a.uavs.size(), b.uavs.size());
  for (std::size_t i = 0; i < a.uavs.size(); ++i) {
    const UavSpec &u = a.uavs[i], &v = b.uavs[i];
    EXPECT_EQ(u.id, v.id);
    EXPECT_EQ(std::tie(u.x, u.y, u.z, u.theta_deg, u.v, u.omega, u.vz, u.altitude_cmd),
              std::tie(v.x, v.y, v.z, v.theta_deg, v.v, v.omega, v.vz, v.altitude_cmd));
  }
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (std::size_t i = 0; i < a.targets.size(); ++i) {
    const TargetSpec &t = a.targets[i], &r = b.targets[i];
    EXPECT_EQ(std::tie(t.id, t.x, t.y, t.z), std::tie(r.id, r.x, r.y, r.z));
    EXPECT_EQ(t.motion.type, r.motion.type);
    EXPECT_EQ(std::tie(t.motion.vx, t.motion.vy, t.motion.radius, t.motion.omega, t.motion.phase_deg),
              std::tie(r.motion.vx, r.motion.vy, r.motion.radius, r.motion.omega, r.motion.phase_deg));
  }
}

TEST(ScenarioYaml, EveryBuiltinRoundTripsExactly) {
  for (const std::string& name : builtin_scenario_names()) {
    SCOPED_TRACE(name);
    const Scenario s = load_scenario(name);
    expect_identical(s, parse_scenario(scenario_to_yaml(s), "roundtrip"));
  }
}

TEST(ScenarioYaml, OverridesAndAwkwardValuesRoundTrip) {
  const Scenario s = load_scenario(
      "paper_fig5", {{"kappa", "0.1"}, {"dt", "0.003"}, {"t_end", "0.9"}, {"K", "-1.1,0.1,0,0,-0.7,0,0,0,-2"},
                     {"psi", "0.3,-0.2,1e-3"}});
  Scenario t = s;
  t.description = "quote \" backslash \\ and a\nnewline";
  t.uavs[0].x = 1.0 / 3.0;
  expect_identical(t, parse_scenario(scenario_to_yaml(t), "roundtrip"));
}

}  // namespace
}  // namespace swarm
