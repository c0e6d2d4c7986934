// The paper's claims on the shipped scenarios (README "What the shipped scenarios
// reproduce"), run through the same in-process path as `swarm run --in-process`. Every
// figure README quotes is pinned to the precision README prints it with, and every
// summary.json is checked against an independent recomputation from its trajectory.csv.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "sim/in_process_run.hpp"
#include "tests/support/csv.hpp"
#include "tests/support/test_dir.hpp"
#include "tests/support/trajectory_metrics.hpp"

namespace swarm {
namespace {

using swarm::testing::TestDir;

// README prints distances with 2 decimals (e.g. "3.92 m"): pinned to +-0.005 m.
constexpr double kTwoDecimals = 0.005;

// Runs builtin `name` in process with every tick recorded, in the test's own folder. The
// summary.json read back from disk must equal what finish() returned, and the metrics
// recomputed from trajectory.csv must equal it (1e-12 relative; times, ids exactly); every
// row's footprint and reference must be the model's.
nlohmann::json run_checked(const std::string& name, const std::vector<ParamOverride>& sets = {}) {
  const Scenario s = load_scenario(name, sets);
  const TestDir dir(name);
  RunRecorder recorder(s, dir.path(), 1);
  run_in_process(s, recorder);
  const nlohmann::json returned = recorder.finish();
  const auto summary = nlohmann::json::parse(testing::read_text(dir / "summary.json"));
  EXPECT_EQ(summary, returned) << name;
  // The recomputation assumes every UAV active at every tick.
  EXPECT_TRUE(summary.at("events").empty()) << name << ": " << summary["events"].dump();
  const auto rows = testing::read_trajectory(dir / "trajectory.csv");
  EXPECT_TRUE(testing::trajectory_consistent(s, rows, 1e-12)) << name;
  EXPECT_TRUE(testing::metrics_match_summary(testing::recompute_metrics(s, rows), summary, 1e-12))
      << name;
  return summary;
}

std::map<int, nlohmann::json> by_id(const nlohmann::json& s) {
  std::map<int, nlohmann::json> out;
  for (const auto& u : s.at("uavs")) out[u.at("id").get<int>()] = u;
  return out;
}

double spread_around_target(const nlohmann::json& s) {
  for (const auto& f : s["footprint_spread"]) {
    if (f["target"].get<int>() != -1) return f["max_distance"].get<double>();
  }
  return -1;
}

TEST(PaperScenarios, Fig2WithoutRepulsionUavs2And3Collide) {
  const auto s = run_checked("paper_fig2");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_TRUE(s["collision"].get<bool>());
  // README: "UAVs 2 and 3 come within 1.28 m (< 2 m)".
  EXPECT_EQ(s["min_pair_distance"]["pair"], (nlohmann::json{2, 3}));
  EXPECT_NEAR(s["min_pair_distance"]["value"].get<double>(), 1.28, kTwoDecimals);
  EXPECT_EQ(s["collision_radius"].get<double>(), 2.0);
  // "two UAVs collide": that pair and no other.
  ASSERT_EQ(s["collision_pairs"].size(), 1u) << s["collision_pairs"].dump();
  EXPECT_EQ(s["collision_pairs"][0]["pair"], (nlohmann::json{2, 3}));
}

TEST(PaperScenarios, Fig3GaussianRepulsionAvoidsCollision) {
  const auto s = run_checked("paper_fig3");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_FALSE(s["collision"].get<bool>());
  EXPECT_TRUE(s["collision_pairs"].empty());
  // README: "min distance 3.92 m; footprints within 4.82 m of the target at the end".
  EXPECT_NEAR(s["min_pair_distance"]["value"].get<double>(), 3.92, kTwoDecimals);
  EXPECT_NEAR(spread_around_target(s), 4.82, kTwoDecimals);
}

TEST(PaperScenarios, Fig4AltitudeRepulsionAvoidsCollisionInASmallerSet) {
  const auto s4 = run_checked("paper_fig4");
  EXPECT_EQ(s4["status"], "completed");
  EXPECT_FALSE(s4["collision"].get<bool>());
  EXPECT_TRUE(s4["collision_pairs"].empty());
  // README: "min distance 2.70 m; footprints within 1.25 m of the target".
  EXPECT_NEAR(s4["min_pair_distance"]["value"].get<double>(), 2.70, kTwoDecimals);
  EXPECT_NEAR(spread_around_target(s4), 1.25, kTwoDecimals);
  // ... "yes: 1.25 m < 4.82 m": smaller than fig. 3's set.
  const auto s3 = run_checked("paper_fig3");
  EXPECT_LT(spread_around_target(s4), spread_around_target(s3));
}

TEST(PaperScenarios, Fig5Uav1TakesTarget2Uav2Target1Uav3TheCentroid) {
  const auto s = run_checked("paper_fig5");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_FALSE(s["collision"].get<bool>());
  // README: "UAV 1 -> target 2, UAV 2 -> target 1, UAV 3 -> centroid, all within 1e-13 m,
  // converged by 7.6 s; min distance 26.7 m".
  const auto u = by_id(s);
  ASSERT_EQ(u.size(), 3u);
  const std::map<int, int> expected{{1, 2}, {2, 1}, {3, -1}};
  double last_convergence = 0.0;
  for (const auto& [id, target] : expected) {
    const auto& uav = u.at(id);
    EXPECT_EQ(uav["final_assignment"].get<int>(), target) << "UAV " << id;
    EXPECT_LT(uav["final_error_xy"].get<double>(), 1e-13) << "UAV " << id;
    ASSERT_TRUE(uav["convergence_time"].is_number()) << "UAV " << id;
    last_convergence = std::max(last_convergence, uav["convergence_time"].get<double>());
  }
  EXPECT_NEAR(last_convergence, 7.6, 0.05);  // "by 7.6 s", to README's one decimal
  EXPECT_NEAR(s["min_pair_distance"]["value"].get<double>(), 26.7, 0.05);
  // The targets' footprint sets: each target holds exactly the UAV README names.
  for (const auto& f : s["footprint_spread"]) {
    const int target = f["target"].get<int>();
    const int uav = target == -1 ? 3 : target == 2 ? 1 : 2;
    EXPECT_EQ(f["uavs"], nlohmann::json::array({uav})) << "target " << target;
  }
}

// Every shipped scenario, 5 s of it: completes without faults, and its summary.json and
// trajectory.csv pass the same independent checks as the paper figures.
TEST(PaperScenarios, ShippedScenariosAllCompleteAndCheckOut) {
  for (const std::string& name : builtin_scenario_names()) {
    const Scenario s = load_scenario(name, {{"t_end", "5"}});
    const auto summary = run_checked(name, {{"t_end", "5"}});
    EXPECT_EQ(summary["status"], "completed") << name;
    EXPECT_EQ(summary["ticks"].get<long long>(), s.params.num_steps() + 1) << name;
    for (const auto& u : summary["uavs"]) {
      EXPECT_TRUE(std::isfinite(u["max_abs_u"].get<double>())) << name;
      EXPECT_EQ(u["status"], "active") << name;
    }
  }
}

}  // namespace
}  // namespace swarm
