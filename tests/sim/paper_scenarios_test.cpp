// The paper's claims on the shipped scenarios (README "What the scenarios reproduce"), run
// through the same in-process path as `swarm run --in-process`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sim/in_process_run.hpp"

namespace swarm {
namespace {

nlohmann::json run_builtin(const std::string& name, std::vector<ParamOverride> sets = {}) {
  const Scenario s = load_scenario(name, sets);
  // One folder per test and scenario: CTest runs the test cases in parallel processes.
  const auto dir = std::filesystem::path(testing::TempDir()) /
                   (std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) +
                    "_" + name);
  RunRecorder recorder(s, dir, 100);
  run_in_process(s, recorder);
  return recorder.finish();
}

TEST(PaperScenarios, Fig2WithoutRepulsionTwoUavsCollide) {
  const auto s = run_builtin("paper_fig2");
  EXPECT_TRUE(s["collision"].get<bool>());
  EXPECT_LT(s["min_pair_distance"]["value"].get<double>(), s["collision_radius"].get<double>());
  EXPECT_GE(s["collision_pairs"].size(), 1u);
}

TEST(PaperScenarios, Fig3GaussianRepulsionAvoidsCollision) {
  const auto s = run_builtin("paper_fig3");
  EXPECT_FALSE(s["collision"].get<bool>());
  EXPECT_GT(s["min_pair_distance"]["value"].get<double>(), s["collision_radius"].get<double>());
}

TEST(PaperScenarios, Fig4AltitudeRepulsionAvoidsCollision) {
  const auto s = run_builtin("paper_fig4");
  EXPECT_FALSE(s["collision"].get<bool>());
}

double spread_around_target(const nlohmann::json& s) {
  for (const auto& f : s["footprint_spread"]) {
    if (f["target"].get<int>() != -1) return f["max_distance"].get<double>();
  }
  return -1;
}

TEST(PaperScenarios, Fig4FootprintSetIsSmallerThanFig3) {
  const auto fig3 = run_builtin("paper_fig3");
  const auto fig4 = run_builtin("paper_fig4");
  const double s3 = spread_around_target(fig3), s4 = spread_around_target(fig4);
  ASSERT_GT(s3, 0);
  ASSERT_GT(s4, 0);
  EXPECT_LT(s4, s3);
}

TEST(PaperScenarios, Fig5TwoUavsTakeTheTargetsAndTheThirdTheCentroid) {
  const auto s = run_builtin("paper_fig5");
  EXPECT_FALSE(s["collision"].get<bool>());
  std::vector<int> assigned;
  for (const auto& u : s["uavs"]) {
    assigned.push_back(u["final_assignment"].get<int>());
    EXPECT_LT(u["final_error_xy"].get<double>(), 1.0) << u.dump();
    EXPECT_FALSE(u["convergence_time"].is_null());
  }
  std::sort(assigned.begin(), assigned.end());
  EXPECT_EQ(assigned, (std::vector<int>{-1, 1, 2}));
}

TEST(PaperScenarios, ShippedScenariosAllComplete) {
  for (const std::string& name : builtin_scenario_names()) {
    const auto s = run_builtin(name, {{"t_end", "5"}});
    EXPECT_EQ(s["status"], "completed") << name;
    for (const auto& u : s["uavs"]) EXPECT_TRUE(std::isfinite(u["max_abs_u"].get<double>()));
  }
}

}  // namespace
}  // namespace swarm
