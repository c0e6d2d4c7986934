// Per-UAV vehicle limits (MODEL.md §11, "Per-UAV limits"): a UAV's own `limits:` overrides
// params.limits for that UAV alone, in the plant, the guidance and the summary. Flown in
// process: the UAV with a tighter v_max stays inside it at every tick while the others fly
// faster inside theirs, and a UAV is limited even when params.limits is empty.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "common/guidance.hpp"
#include "common/vehicle_limits.hpp"
#include "sim/in_process_run.hpp"
#include "tests/support/test_dir.hpp"

namespace swarm {
namespace {

using swarm::testing::TestDir;

// Two UAVs 150 m from two targets; UAV 2 has a lower top speed and thrust of its own.
const std::string kTwo = R"(name: two_speeds
params:
  t_end: 40
  psi_mode: antisymmetric
  D: {l: 100, w: 100}
  limits: {v_min: 0, v_max: 25, omega_max: 1, vz_max: 5, u1_max: 8, u2_max: 2, u3_max: 5}
uavs:
  - {id: 1, x: -100, y: -10, z: 20, v: 5}
  - {id: 2, x: -100, y: 10, z: 20, v: 5, limits: {v_max: 6, u1_max: 3}}
targets:
  - {id: 1, x: 50, y: -10}
  - {id: 2, x: 50, y: 10}
)";

struct Flown {
  std::map<int, double> max_v;         ///< by UAV id, over every tick
  std::int64_t outside = 0;            ///< (tick, UAV) pairs outside that UAV's own limits
  nlohmann::json summary;
};

Flown fly(const Scenario& s) {
  Flown f;
  const TestDir dir;
  RunRecorder recorder(s, dir.path(), 10);
  run_in_process(s, recorder, nullptr, {}, [&](const TickRecord& r) {
    for (const UavTickRecord& u : r.uavs) {
      if (u.status != VehicleStatus::kActive) continue;
      const VehicleLimits l = limits_of(s, u.id);
      if (!within_limits(u.x, l) || !(std::abs(u.u[0]) <= l.u1_max) ||
          !(std::abs(u.u[1]) <= l.u2_max) || !(std::abs(u.u[2]) <= l.u3_max)) {
        ++f.outside;
      }
      double& m = f.max_v[u.id];
      m = std::max(m, u.x[kV]);
    }
  });
  f.summary = recorder.finish();
  return f;
}

TEST(UavLimits, ATighterVmaxHoldsWhileAnotherUavGoesFaster) {
  const Scenario s = parse_scenario(kTwo, "two_speeds.yaml");
  const Flown f = fly(s);
  EXPECT_EQ(f.outside, 0);
  EXPECT_LE(f.max_v.at(2), 6.0);
  EXPECT_GT(f.max_v.at(1), 15.0);  // the governor's 0.8 · 25 = 20 m/s cruise, far above 6
  EXPECT_EQ(f.summary["status"], "completed");
  for (const auto& u : f.summary["uavs"]) {
    EXPECT_FALSE(u["convergence_time"].is_null()) << "uav " << u["id"];
  }
  // The slow one arrives later: 150 m at ≤ 6 m/s takes more than 25 s.
  EXPECT_GT(f.summary["uavs"][1]["convergence_time"].get<double>(), 25.0);
  EXPECT_LT(f.summary["uavs"][0]["convergence_time"].get<double>(), 25.0);

  // summary.json: the swarm-wide bounds with UAV 1's maxima, UAV 2's own bounds and maxima.
  const nlohmann::json& env = f.summary["envelope"];
  EXPECT_EQ(env["limits"]["v"]["band"], nlohmann::json::array({0.0, 25.0}));
  EXPECT_EQ(env["limits"]["v"]["max"].get<double>(), f.max_v.at(1));
  ASSERT_EQ(env["uav_limits"].size(), 1u);
  const nlohmann::json& own = env["uav_limits"][0];
  EXPECT_EQ(own["uav"], 2);
  EXPECT_EQ(own["v"]["band"], nlohmann::json::array({0.0, 6.0}));
  EXPECT_EQ(own["v"]["max"].get<double>(), f.max_v.at(2));
  EXPECT_EQ(own["u1"]["bound"], 3.0);
  EXPECT_LE(own["u1"]["max_abs"].get<double>(), 3.0);
  EXPECT_EQ(own["omega"]["bound"], 1.0);  // from params.limits
}

TEST(UavLimits, AUavIsLimitedWhenParamsLimitsIsEmpty) {
  std::string text = kTwo;
  text.erase(text.find("  limits: {v_min"), text.find("uavs:") - text.find("  limits: {v_min"));
  text.replace(text.find("{v_max: 6, u1_max: 3}"), 21,
               "{v_min: 0, v_max: 6, omega_max: 1, vz_max: 5, u1_max: 3, u2_max: 2, u3_max: 5}");
  text.replace(text.find("t_end: 40"), 9, "t_end: 8");
  const Scenario s = parse_scenario(text, "one_limited.yaml");
  EXPECT_FALSE(VehicleLimits::from_params(s.params).active);
  const Flown f = fly(s);
  EXPECT_EQ(f.outside, 0);
  EXPECT_LE(f.max_v.at(2), 6.0);
  EXPECT_GT(f.max_v.at(1), 25.0);  // the unlimited law of §3: far faster than any bound here
  const nlohmann::json& env = f.summary["envelope"];
  EXPECT_EQ(env["limits"]["v"]["band"], nlohmann::json::array({nullptr, nullptr}));
  ASSERT_EQ(env["uav_limits"].size(), 1u);
  EXPECT_EQ(env["uav_limits"][0]["uav"], 2);
}

TEST(UavLimits, TheGuidanceResolvesEachUavsLimits) {
  const Scenario s = parse_scenario(kTwo, "two_speeds.yaml");
  const GuidanceConfig c = GuidanceConfig::from_scenario(s);
  ASSERT_EQ(c.uav_limits.size(), 1u);
  EXPECT_EQ(c.limits_for(1), c.limits);
  EXPECT_EQ(c.limits_for(2).v_max, 6.0);
  EXPECT_EQ(c.limits_for(2).u1_max, 3.0);
  EXPECT_EQ(c.limits_for(2).omega_max, 1.0);
  EXPECT_EQ(c.governor_for(1).xy, c.governor.xy);
  EXPECT_EQ(c.governor_for(2).xy, 0.8 * 6.0 * 2.0);  // η v_max (k1 + k2)/(k1 k2)
  // Own limits equal to the swarm-wide set are no entry (nothing differs).
  std::string same = kTwo;
  same.replace(same.find("{v_max: 6, u1_max: 3}"), 21, "{v_max: 25}");
  EXPECT_TRUE(GuidanceConfig::from_scenario(parse_scenario(same, "same.yaml")).uav_limits.empty());
}

// Without a UAV's own limits the run is the swarm-wide one bit for bit: a UAV that repeats
// the swarm-wide values changes no number of the trajectory.
TEST(UavLimits, OwnLimitsEqualToParamsChangeNothing) {
  std::string same = kTwo;
  same.replace(same.find("{v_max: 6, u1_max: 3}"), 21, "{v_max: 25, u1_max: 8}");
  std::string none = kTwo;
  none.replace(none.find(", limits: {v_max: 6, u1_max: 3}"), 31, "");
  std::vector<StateVector> a, b;
  for (auto [text, out] : {std::pair{&same, &a}, std::pair{&none, &b}}) {
    Scenario s = parse_scenario(*text, "x.yaml", {{"t_end", "5"}});
    const TestDir dir(out == &a ? "a" : "b");
    RunRecorder recorder(s, dir.path(), 100);
    run_in_process(s, recorder, nullptr, {}, [&](const TickRecord& r) {
      for (const UavTickRecord& u : r.uavs) out->push_back(u.x);
    });
    const nlohmann::json summary = recorder.finish();
    EXPECT_FALSE(summary["envelope"].contains("uav_limits"));
  }
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "record " << i;
}

}  // namespace
}  // namespace swarm
