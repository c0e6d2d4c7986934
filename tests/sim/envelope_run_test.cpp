// The shipped limits and obstacle scenarios flown in process (MODEL.md §11-§12): every
// state in trajectory.csv and every applied control inside its limits at every tick, no body
// inside a static obstacle's clearance (recomputed from trajectory.csv, independently of the
// summary), far targets converged, the local minimum reported `stuck`, and the scenarios
// without limits or obstacles unchanged (no "envelope" in their summary).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "common/obstacles.hpp"
#include "common/vehicle_limits.hpp"
#include "sim/in_process_run.hpp"
#include "tests/support/test_dir.hpp"
#include "tests/support/trajectory_metrics.hpp"

namespace swarm {
namespace {

using swarm::testing::TestDir;

struct Flown {
  Scenario scenario;
  nlohmann::json summary;
  std::vector<testing::TrajectoryRow> rows;
};

// Runs `name`, checking every applied control against the limits as the ticks go by.
Flown fly(const std::string& name, const std::vector<ParamOverride>& sets = {}) {
  Flown f{load_scenario(name, sets), {}, {}};
  const std::vector<VehicleLimits> limits = uav_limits(f.scenario);  // each UAV's own
  const TestDir dir(name);
  RunRecorder recorder(f.scenario, dir.path(), 1);
  std::int64_t outside = 0;
  run_in_process(f.scenario, recorder, nullptr, {}, [&](const TickRecord& r) {
    for (std::size_t i = 0; i < r.uavs.size(); ++i) {
      const UavTickRecord& u = r.uavs[i];
      const VehicleLimits& l = limits[i];
      if (u.status != VehicleStatus::kActive) continue;
      if (!(std::abs(u.u[0]) <= l.u1_max && std::abs(u.u[1]) <= l.u2_max &&
            std::abs(u.u[2]) <= l.u3_max)) {
        ++outside;
      }
    }
  });
  EXPECT_EQ(outside, 0) << name << ": controls outside their bounds";
  f.summary = recorder.finish();
  f.rows = testing::read_trajectory(dir.path() / "trajectory.csv");
  return f;
}

void expect_states_inside(const Flown& f) {
  std::int64_t outside = 0;
  for (const testing::TrajectoryRow& r : f.rows) {
    const VehicleLimits l = limits_of(f.scenario, r.id);  // the UAV's own resolved set
    ASSERT_TRUE(l.active) << "uav " << r.id;
    if (!(r.x[kV] >= l.v_min && r.x[kV] <= l.v_max && std::abs(r.x[kOmega]) <= l.omega_max &&
          std::abs(r.x[kVz]) <= l.vz_max)) {
      ++outside;
    }
  }
  EXPECT_EQ(outside, 0) << f.scenario.name << ": rows of trajectory.csv outside the limits";
}

// The smallest clearance margin over trajectory.csv, per obstacle.
std::vector<double> min_margins(const Flown& f) {
  std::vector<double> out(f.scenario.obstacles.size(), VehicleLimits::kInf);
  for (const testing::TrajectoryRow& r : f.rows) {
    const auto obstacles = evaluate_obstacles(f.scenario.obstacles, r.t);
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      out[o] = std::min(out[o], clearance_margin(obstacles[o], {r.x[kRx], r.x[kRy], r.x[kRz]}));
    }
  }
  return out;
}

bool has_event(const nlohmann::json& s, const std::string& what, int uav) {
  for (const auto& e : s["events"]) {
    if (e["event"] == what && e["uav"] == uav) return true;
  }
  return false;
}

TEST(EnvelopeRun, FarTargetsConvergeInsideTheLimitsWithoutFault) {
  const Flown f = fly("far_targets");
  expect_states_inside(f);
  EXPECT_EQ(f.summary["status"], "completed");
  EXPECT_TRUE(f.summary["events"].empty()) << f.summary["events"].dump();
  for (const auto& u : f.summary["uavs"]) {
    EXPECT_FALSE(u["convergence_time"].is_null()) << "uav " << u["id"];
    EXPECT_LT(u["final_error_xy"].get<double>(), 1.0) << "uav " << u["id"];
  }
  // The governor's terminal speed: 0.8 v_max.
  EXPECT_LE(f.summary["envelope"]["limits"]["v"]["max"].get<double>(), 25.0);
}

TEST(EnvelopeRun, NoBodyInsideAStaticObstacleClearance) {
  const Flown f = fly("obstacles_static");
  expect_states_inside(f);
  EXPECT_EQ(f.summary["status"], "completed");
  const std::vector<double> margins = min_margins(f);
  for (std::size_t o = 0; o < margins.size(); ++o) {
    EXPECT_GE(margins[o], 0.0) << "obstacle " << f.scenario.obstacles[o].id;
    EXPECT_FALSE(f.summary["envelope"]["obstacles"][o]["breached"].get<bool>());
    EXPECT_NEAR(f.summary["envelope"]["obstacles"][o]["min_margin"].get<double>(), margins[o], 1e-12);
  }
  // Five of six get through; UAV 2 is held in front of cylinder 1 (README of scenarios/).
  int converged = 0;
  for (const auto& u : f.summary["uavs"]) converged += u["convergence_time"].is_null() ? 0 : 1;
  EXPECT_EQ(converged, 5);
  EXPECT_TRUE(has_event(f.summary, "stuck", 2));
}

TEST(EnvelopeRun, MovingObstacleThroughTheSwarmBreachesNothing) {
  const Flown f = fly("obstacles_moving");
  expect_states_inside(f);
  for (const double m : min_margins(f)) EXPECT_GE(m, 0.0);
  EXPECT_TRUE(f.summary["events"].empty()) << f.summary["events"].dump();
  for (const auto& u : f.summary["uavs"]) EXPECT_LT(u["final_error_xy"].get<double>(), 1.0);
}

TEST(EnvelopeRun, TheLocalMinimumIsReportedStuck) {
  const Flown f = fly("local_minimum");
  expect_states_inside(f);
  EXPECT_TRUE(has_event(f.summary, "stuck", 1)) << f.summary["events"].dump();
  const auto& stuck = f.summary["envelope"]["stuck"];
  ASSERT_EQ(stuck.size(), 1u);
  EXPECT_TRUE(stuck[0]["stuck_at_end"].get<bool>());
  for (const double m : min_margins(f)) EXPECT_GE(m, 0.0);
  // Stopped in front of the obstacle: it never got past x = 0.
  EXPECT_LT(f.rows.back().x[kRx], 0.0);
  EXPECT_EQ(f.rows.back().x[kV], 0.0);
}

// Per-UAV limits (MODEL.md §11): UAVs 3 and 4 fly their own tighter v_max (4 also its own
// ω_max and u1_max) while 1 and 2 cruise faster inside the swarm-wide set; all converge.
TEST(EnvelopeRun, MixedLimitsEachUavInsideItsOwn) {
  const Flown f = fly("mixed_limits");
  expect_states_inside(f);
  EXPECT_EQ(f.summary["status"], "completed");
  EXPECT_TRUE(f.summary["events"].empty()) << f.summary["events"].dump();
  for (const auto& u : f.summary["uavs"]) {
    EXPECT_FALSE(u["convergence_time"].is_null()) << "uav " << u["id"];
    EXPECT_LT(u["final_error_xy"].get<double>(), 1.0) << "uav " << u["id"];
  }
  std::map<int, double> max_v, max_omega;
  for (const testing::TrajectoryRow& r : f.rows) {
    max_v[r.id] = std::max(max_v[r.id], r.x[kV]);
    max_omega[r.id] = std::max(max_omega[r.id], std::abs(r.x[kOmega]));
  }
  EXPECT_LE(max_v.at(3), 12.0);
  EXPECT_LE(max_v.at(4), 12.0);
  EXPECT_LE(max_omega.at(4), 0.5);
  EXPECT_GT(std::max(max_v.at(1), max_v.at(2)), 15.0);  // the swarm-wide 0.8 · 25 cruise
  const auto& env = f.summary["envelope"];
  ASSERT_EQ(env["uav_limits"].size(), 2u);
  EXPECT_EQ(env["uav_limits"][0]["uav"], 3);
  EXPECT_EQ(env["uav_limits"][1]["uav"], 4);
  EXPECT_EQ(env["uav_limits"][1]["omega"]["bound"], 0.5);
  EXPECT_EQ(env["uav_limits"][1]["u1"]["bound"], 4.0);
  EXPECT_LE(env["uav_limits"][1]["u1"]["max_abs"].get<double>(), 4.0);
  EXPECT_EQ(env["uav_limits"][0]["omega"]["bound"], 1.0);  // UAV 3: ω_max from params.limits
  EXPECT_NEAR(env["limits"]["v"]["max"].get<double>(), std::max(max_v.at(1), max_v.at(2)), 1e-12);
}

TEST(EnvelopeRun, WithoutLimitsAndObstaclesTheSummaryHasNoEnvelope) {
  const Flown f = fly("paper_fig5", {{"t_end", "2"}});
  EXPECT_FALSE(f.summary.contains("envelope"));
}

}  // namespace
}  // namespace swarm
