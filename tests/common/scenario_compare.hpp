#pragma once
// expect_same_scenario(a, b): GoogleTest expectations that two Scenarios are equal field for
// field (doubles exactly). The parameters are compared row by row through the parameter
// table, so a new parameter is compared without touching this file.

#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "common/scenario.hpp"
#include "common/scenario_params.hpp"

namespace swarm::scenario_testing {

inline void expect_same_scenario(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  for (const ParamDescriptor& d : scenario_param_table()) {
    // Shortest round-trip text: equal exactly when the values are (and -0 differs from 0).
    EXPECT_EQ(param_value_yaml(d, a.params), param_value_yaml(d, b.params))
        << "params." << d.key;
  }
  ASSERT_EQ(a.uavs.size(), b.uavs.size());
  for (std::size_t i = 0; i < a.uavs.size(); ++i) {
    const UavSpec &u = a.uavs[i], &v = b.uavs[i];
    EXPECT_EQ(std::tie(u.id, u.x, u.y, u.z, u.theta_deg, u.v, u.omega, u.vz, u.altitude_cmd),
              std::tie(v.id, v.x, v.y, v.z, v.theta_deg, v.v, v.omega, v.vz, v.altitude_cmd))
        << "uavs[" << i << "]";
    const UavLimitSpec &l = u.limits, &k = v.limits;
    EXPECT_EQ(std::tie(l.v_min, l.v_max, l.omega_max, l.vz_max, l.u1_max, l.u2_max, l.u3_max,
                       l.governor),
              std::tie(k.v_min, k.v_max, k.omega_max, k.vz_max, k.u1_max, k.u2_max, k.u3_max,
                       k.governor))
        << "uavs[" << i << "].limits";
  }
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (std::size_t i = 0; i < a.targets.size(); ++i) {
    const TargetSpec &t = a.targets[i], &r = b.targets[i];
    const TargetMotionSpec &m = t.motion, &n = r.motion;
    EXPECT_EQ(std::tie(t.id, t.x, t.y, t.z), std::tie(r.id, r.x, r.y, r.z)) << "targets[" << i << "]";
    EXPECT_EQ(std::tie(m.type, m.vx, m.vy, m.radius, m.omega, m.phase_deg),
              std::tie(n.type, n.vx, n.vy, n.radius, n.omega, n.phase_deg))
        << "targets[" << i << "].motion";
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const ObstacleSpec &o = a.obstacles[i], &q = b.obstacles[i];
    const TargetMotionSpec &m = o.motion, &n = q.motion;
    EXPECT_EQ(std::tie(o.id, o.shape, o.x, o.y, o.z, o.radius, o.height, o.clearance),
              std::tie(q.id, q.shape, q.x, q.y, q.z, q.radius, q.height, q.clearance))
        << "obstacles[" << i << "]";
    EXPECT_EQ(std::tie(m.type, m.vx, m.vy, m.radius, m.omega, m.phase_deg),
              std::tie(n.type, n.vx, n.vy, n.radius, n.omega, n.phase_deg))
        << "obstacles[" << i << "].motion";
  }
  ASSERT_EQ(a.links.has_value(), b.links.has_value()) << "links";
  if (a.links) {
    const LinkParams &l = *a.links, &m = *b.links;
    EXPECT_EQ(std::tie(l.loss, l.delay_ticks, l.range_m, l.seed),
              std::tie(m.loss, m.delay_ticks, m.range_m, m.seed))
        << "links";
  }
}

}  // namespace swarm::scenario_testing
