// The `params.limits` and `obstacles:` sections of the scenario loader (MODEL.md §11-§12):
// every bad limit or obstacle is a ScenarioError naming the key and the line.
#include <gtest/gtest.h>

#include <string>

#include "common/scenario.hpp"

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

}  // namespace
}  // namespace swarm
