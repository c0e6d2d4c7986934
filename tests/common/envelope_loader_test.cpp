// The `params.limits` and `obstacles:` sections of the scenario loader (MODEL.md §11-§12):
// every bad limit or obstacle is a ScenarioError naming the key and the line.
#include <gtest/gtest.h>

#include <string>

#include "common/scenario.hpp"
#include "common/vehicle_limits.hpp"

namespace swarm {
namespace {

const std::string kHead = R"(name: env
params:
  t_end: 1
  limits:
    v_min: 0
    v_max: 25
    u1_max: 8
    u3_max: 5
uavs:
  - {id: 1, x: -100, y: 0, z: 20, v: 10}
targets:
  - {id: 1, x: 100, y: 0}
)";

void expect_error(const std::string& text, const std::string& key, int line,
                  const std::string& fragment) {
  try {
    parse_scenario(text, "env.yaml");
    ADD_FAILURE() << "accepted; expected an error at " << key;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(EnvelopeLoader, AGoodScenarioLoads) {
  const Scenario s = parse_scenario(kHead + R"(obstacles:
  - {id: 2, shape: sphere, x: 0, y: 30, z: 20, radius: 4}
  - {id: 1, shape: cylinder, x: 0, y: 0, radius: 10, height: 40, clearance: 1,
     motion: {type: constant_velocity, vx: 1}}
)", "env.yaml");
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].id, 1);  // sorted by id
  EXPECT_EQ(s.obstacles[0].clearance, 1.0);
  EXPECT_EQ(s.obstacles[1].clearance, s.params.obstacle_clearance);
  EXPECT_EQ(s.obstacles[0].motion.type, TargetMotionSpec::Type::kConstantVelocity);
  EXPECT_EQ(*s.params.limit_v_max, 25.0);
  EXPECT_FALSE(s.params.limit_omega_max.has_value());
}

TEST(EnvelopeLoader, BadLimits) {
  std::string t = kHead;
  t.replace(t.find("v_min: 0"), 8, "v_min: 30");
  expect_error(t, "params.limits.v_min", 5, "speed band is empty");
  t = kHead;
  t.replace(t.find("v_max: 25"), 9, "v_max: -1");
  expect_error(t, "params.limits.v_max", 6, "must be > 0");
  t = kHead;
  t.replace(t.find("u1_max: 8"), 9, "u1_max: .nan");
  expect_error(t, "params.limits.u1_max", 7, "finite");
  t = kHead;
  t.replace(t.find("u3_max: 5"), 9, "u3_max: 5\n    u4_max: 1");
  expect_error(t, "params.limits.u4_max", 9, "unknown key 'u4_max'");
  t = kHead;
  t.replace(t.find("v: 10}"), 6, "v: 30}");
  expect_error(t, "uavs[0].v", 10, "outside the band [0, 25]");
  t = kHead;
  t.replace(t.find("t_end: 1"), 8, "t_end: 1\n  K: [[-1, 0, 0], [0, -1, 0], [0, 0, -1]]");
  expect_error(t, "params.K", 4, "K = −k2 I");
  t = kHead;
  t.replace(t.find("u3_max: 5"), 9, "governor: 1.5");
  expect_error(t, "params.limits.governor", 8, "(0, 1]");
}

TEST(EnvelopeLoader, BadObstacles) {
  expect_error(kHead + "obstacles:\n  - {id: 1, shape: cylinder, x: 0, y: 0, radius: -2, height: 4}\n",
               "obstacles[0].radius", 14, "must be > 0");
  expect_error(kHead + "obstacles:\n  - {id: 1, shape: cube, x: 0, y: 0, radius: 2}\n",
               "obstacles[0].shape", 14, "cylinder, sphere");
  expect_error(kHead + "obstacles:\n  - {id: 1, shape: sphere, x: 0, y: 0, z: 5, radius: 2, height: 3}\n",
               "obstacles[0].height", 14, "a sphere has no height");
  expect_error(kHead + "obstacles:\n  - {id: 1, shape: cylinder, x: 0, y: 0, radius: 2, height: 3, colour: red}\n",
               "obstacles[0].colour", 14, "unknown key 'colour'");
  expect_error(kHead + "obstacles:\n  - {id: 1, shape: cylinder, x: 0, y: 0, radius: 2, height: .inf}\n",
               "obstacles[0].height", 14, "finite");
  expect_error(kHead + "obstacles:\n  - {id: 1, shape: cylinder, x: 0, y: 0, radius: 2, height: 3, clearance: -1}\n",
               "obstacles[0].clearance", 14, "must be >= 0");
  expect_error(kHead + "obstacles:\n  - {id: 1, shape: sphere, x: 0, y: 0, z: 5, radius: 2}\n"
                       "  - {id: 1, shape: sphere, x: 9, y: 0, z: 5, radius: 2}\n",
               "obstacles[1].id", 15, "duplicate obstacle id 1");
  // An obstacle over a UAV's start (UAV 1 at (-100, 0, 20), 10 m/s: braking 6.3 m).
  expect_error(kHead + "obstacles:\n  - {id: 4, shape: cylinder, x: -103, y: 0, radius: 1, height: 30}\n",
               "obstacles[0]", 14, "UAV 1 starts at (-100, 0, 20)");
  expect_error(kHead + "obstacles:\n  - {id: 4, shape: cylinder, x: -108.5, y: 0, radius: 1, height: 30}\n",
               "obstacles[0]", 14, "less than its braking distance");
}

TEST(EnvelopeLoader, ObstaclesNeedTheBarrierLimits) {
  std::string t = kHead;
  t.replace(t.find("    u1_max: 8\n"), 13, "");
  expect_error(t + "obstacles:\n  - {id: 1, shape: sphere, x: 0, y: 0, z: 5, radius: 2}\n",
               "params.limits.u1_max", 3, "obstacles need a thrust bound");
  t = kHead;
  t.replace(t.find("v_min: 0"), 8, "v_min: 1");
  expect_error(t + "obstacles:\n  - {id: 1, shape: sphere, x: 0, y: 0, z: 5, radius: 2}\n",
               "params.limits.v_min", 5, "must be <= 0 m/s with obstacles");
  // An empty list is no obstacles (and needs no limits).
  EXPECT_TRUE(parse_scenario(kHead + "obstacles: []\n", "env.yaml").obstacles.empty());
}

TEST(EnvelopeLoader, OverridesReachTheLimits) {
  const Scenario s = parse_scenario(kHead, "env.yaml", {{"limits.omega_max", "0.5"}});
  EXPECT_EQ(*s.params.limit_omega_max, 0.5);
  try {
    parse_scenario(kHead, "env.yaml", {{"limits.v_max", "-3"}});
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "--set");
    EXPECT_EQ(e.key(), "params.limits.v_max");
  }
}

// ---- Per-UAV limits: a UAV's own `limits:` overrides params.limits key by key ----

// Line 10: UAV 1; line 11: UAV 2 (its limits on the same line).
const std::string kPerUav = R"(name: env
params:
  t_end: 1
  limits:
    v_min: 0
    v_max: 25
    u1_max: 8
    u3_max: 5
uavs:
  - {id: 1, x: -100, y: 0, z: 20, v: 10}
  - {id: 2, x: -100, y: 50, z: 20, v: 5, limits: {v_max: 6, omega_max: 0.5}}
targets:
  - {id: 1, x: 100, y: 0}
)";

std::string with(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(EnvelopeLoader, AUavsOwnLimitsOverrideKeyByKey) {
  const Scenario s = parse_scenario(kPerUav, "env.yaml");
  ASSERT_EQ(s.uavs.size(), 2u);
  EXPECT_FALSE(s.uavs[0].limits.any());
  EXPECT_EQ(*s.uavs[1].limits.v_max, 6.0);
  EXPECT_EQ(*s.uavs[1].limits.omega_max, 0.5);
  EXPECT_FALSE(s.uavs[1].limits.u1_max.has_value());
  const VehicleLimits swarm = VehicleLimits::from_params(s.params);
  EXPECT_EQ(VehicleLimits::for_uav(s.params, s.uavs[0]), swarm);  // no own limits: the same
  const VehicleLimits own = VehicleLimits::for_uav(s.params, s.uavs[1]);
  EXPECT_TRUE(own.active);
  EXPECT_EQ(own.v_max, 6.0);
  EXPECT_EQ(own.omega_max, 0.5);
  EXPECT_EQ(own.v_min, 0.0);    // from params.limits
  EXPECT_EQ(own.u1_max, 8.0);   // from params.limits
  EXPECT_EQ(own.u2_max, VehicleLimits::kInf);  // given by neither
  EXPECT_EQ(own.governor, 0.8);
  EXPECT_EQ(limits_of(s, 2), own);
  EXPECT_EQ(limits_of(s, 1), swarm);
  EXPECT_EQ(limits_of(s, 99), swarm);  // not a UAV of the scenario
  const std::vector<VehicleLimits> all = uav_limits(s);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0], swarm);
  EXPECT_EQ(all[1], own);
}

TEST(EnvelopeLoader, AUavIsLimitedWithoutParamsLimits) {
  const Scenario s = parse_scenario(with(kPerUav, R"(  limits:
    v_min: 0
    v_max: 25
    u1_max: 8
    u3_max: 5
)", ""), "env.yaml");
  EXPECT_FALSE(VehicleLimits::from_params(s.params).active);
  EXPECT_FALSE(VehicleLimits::for_uav(s.params, s.uavs[0]).active);
  const VehicleLimits own = VehicleLimits::for_uav(s.params, s.uavs[1]);
  EXPECT_TRUE(own.active);
  EXPECT_EQ(own.v_max, 6.0);
  EXPECT_EQ(own.v_min, -VehicleLimits::kInf);
  // The governor alone limits nothing (as in params.limits).
  const Scenario g = parse_scenario(
      with(kPerUav, "limits: {v_max: 6, omega_max: 0.5}", "limits: {governor: 0.5}"), "env.yaml");
  EXPECT_EQ(VehicleLimits::for_uav(g.params, g.uavs[1]).governor, 0.5);
  EXPECT_EQ(VehicleLimits::for_uav(g.params, g.uavs[1]).v_max, 25.0);
}

TEST(EnvelopeLoader, BadUavLimitsNameTheUavKeyAndLine) {
  expect_error(with(kPerUav, "v_max: 6,", "v_max: -1,"), "uavs[1].limits.v_max", 11,
               "must be > 0 m/s");
  expect_error(with(kPerUav, "v_max: 6,", "v_max: .nan,"), "uavs[1].limits.v_max", 11, "finite");
  expect_error(with(kPerUav, "omega_max: 0.5", "omega_max: 0"), "uavs[1].limits.omega_max", 11,
               "must be > 0 rad/s");
  expect_error(with(kPerUav, "omega_max: 0.5", "governor: 1.5"), "uavs[1].limits.governor", 11,
               "(0, 1]");
  expect_error(with(kPerUav, "omega_max: 0.5", "u4_max: 1"), "uavs[1].limits.u4_max", 11,
               "unknown key 'u4_max'");
  expect_error(with(kPerUav, "limits: {v_max: 6, omega_max: 0.5}", "limits: 6"),
               "uavs[1].limits", 11, "expected a mapping");
  // The resolved band: the UAV's own v_min above params.limits.v_max, or its own pair.
  expect_error(with(kPerUav, "v_max: 6,", "v_min: 30,"), "uavs[1].limits.v_min", 11,
               "speed band is empty: v_min = 30 m/s exceeds v_max = 25 m/s (params.limits)");
  expect_error(with(kPerUav, "v_max: 6,", "v_min: 7, v_max: 6,"), "uavs[1].limits.v_min", 11,
               "speed band is empty");
  expect_error(with(kPerUav, "v: 10}", "v: 10, limits: {v_min: 0.5, v_max: 0.1}}"),
               "uavs[0].limits.v_min", 10, "speed band is empty");
  // The start inside the UAV's own band (its speed 5 above its own v_max 4).
  expect_error(with(kPerUav, "v_max: 6,", "v_max: 4,"), "uavs[1].v", 11,
               "initial speed 5 lies outside the band [0, 4] of uavs[1].limits over params.limits");
  // An explicit K with a UAV's limits only.
  expect_error(with(kPerUav, R"(  limits:
    v_min: 0
    v_max: 25
    u1_max: 8
    u3_max: 5
)", "  K: [[-1, 0, 0], [0, -1, 0], [0, 0, -1]]\n"), "params.K", 4, "uavs[1].limits");
}

TEST(EnvelopeLoader, ObstaclesNeedTheBarrierLimitsOfEveryUav) {
  const std::string obstacle = "obstacles:\n  - {id: 1, shape: sphere, x: 0, y: 0, z: 5, radius: 2}\n";
  // A UAV's own v_min > 0 is blamed where it is written.
  expect_error(with(kPerUav, "v_max: 6,", "v_min: 1, v_max: 6,") + obstacle, "uavs[1].limits.v_min",
               11, "must be <= 0 m/s with obstacles");
  // No params.limits: UAV 2 brings its own bounds, UAV 1 has none.
  const std::string bare = with(kPerUav, R"(  limits:
    v_min: 0
    v_max: 25
    u1_max: 8
    u3_max: 5
)", "");
  expect_error(with(bare, "limits: {v_max: 6, omega_max: 0.5}", "limits: {u1_max: 4, u3_max: 3}") +
                   obstacle,
               "params.limits.u1_max", 3, "UAV 1 has none of its own");
  // Both with their own bounds: accepted, and the start check brakes with each one's own.
  const Scenario s = parse_scenario(
      with(with(bare, "v: 10}", "v: 10, limits: {u1_max: 8, u3_max: 5}}"),
           "limits: {v_max: 6, omega_max: 0.5}", "limits: {u1_max: 4, u3_max: 3}") +
          obstacle,
      "env.yaml");
  EXPECT_EQ(s.obstacles.size(), 1u);
  // UAV 2 (5 m/s, u1_max 1: braking 12.5 m) next to a cylinder 10 m away is refused, while
  // UAV 1 with params' 8 N would stop in time.
  expect_error(with(kPerUav, "limits: {v_max: 6, omega_max: 0.5}", "limits: {u1_max: 1}") +
                   "obstacles:\n  - {id: 3, shape: cylinder, x: -88, y: 50, radius: 1, height: 30}\n",
               "obstacles[0]", 15, "UAV 2 starts at (-100, 50, 20)");
}

}  // namespace
}  // namespace swarm
