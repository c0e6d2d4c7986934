// The in-process path with emulated links (MODEL.md §10): ideal links change nothing,
// lossy/delayed/ranged links are deterministic, and the age rule bounds what is used.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "sim/in_process_run.hpp"
#include "tests/support/test_dir.hpp"

namespace swarm {
namespace {

using swarm::testing::TestDir;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct RunOut {
  std::vector<TickRecord> ticks;
  nlohmann::json summary;
  std::string trajectory;
};

RunOut run_once(const Scenario& s, const std::string& sub) {
  const TestDir dir(sub);
  RunOut out;
  RunRecorder recorder(s, dir.path(), 1);
  run_in_process(s, recorder, nullptr, {}, [&](const TickRecord& r) { out.ticks.push_back(r); });
  out.summary = recorder.finish();
  out.trajectory = slurp(dir / "trajectory.csv");
  return out;
}

void expect_same_flight(const RunOut& a, const RunOut& b) {
  ASSERT_EQ(a.ticks.size(), b.ticks.size());
  for (std::size_t k = 0; k < a.ticks.size(); ++k) {
    for (std::size_t i = 0; i < a.ticks[k].uavs.size(); ++i) {
      const UavTickRecord& x = a.ticks[k].uavs[i];
      const UavTickRecord& y = b.ticks[k].uavs[i];
      ASSERT_EQ(x.x, y.x) << "tick " << k << " uav " << x.id;
      ASSERT_EQ(x.u, y.u) << "tick " << k << " uav " << x.id;
      ASSERT_EQ(x.target_index, y.target_index) << "tick " << k << " uav " << x.id;
    }
  }
}

class IdealLinks : public ::testing::TestWithParam<const char*> {};

TEST_P(IdealLinks, EqualTheRunWithoutLinksBitForBit) {
  Scenario plain = load_scenario(GetParam(), {{"t_end", "8"}});
  Scenario linked = plain;
  linked.links = LinkParams{};  // no loss, no delay, no range limit
  const RunOut a = run_once(plain, "plain");
  const RunOut b = run_once(linked, "linked");
  expect_same_flight(a, b);
  EXPECT_EQ(a.trajectory, b.trajectory);
  ASSERT_TRUE(b.summary.contains("links"));
  EXPECT_FALSE(a.summary.contains("links"));
  const nlohmann::json& l = b.summary["links"];
  EXPECT_EQ(l["incomplete_table_decisions"], 0);
  EXPECT_EQ(l["disagreement_ticks"], 0);
  EXPECT_EQ(l["conflict_ticks"], 0);
  EXPECT_EQ(l["off_reference_ticks"], 0);
  EXPECT_EQ(l["settled_t"], 0.0);
  EXPECT_EQ(l["row_age"]["max_ticks"], 0);
  nlohmann::json rest = b.summary;
  rest.erase("links");
  EXPECT_EQ(rest, a.summary);
}

INSTANTIATE_TEST_SUITE_P(Shipped, IdealLinks,
                         ::testing::Values("paper_fig3", "paper_fig5", "moving_targets",
                                           "swarm_24x4"));

TEST(LossyLinks, AreDeterministicAndShowInTheSummary) {
  Scenario s = load_scenario("swarm_24x4", {{"t_end", "6"}});
  s.links = LinkParams{0.3, 3, 150.0, 12345};
  const RunOut a = run_once(s, "a");
  const RunOut b = run_once(s, "b");
  expect_same_flight(a, b);
  EXPECT_EQ(a.trajectory, b.trajectory);
  EXPECT_EQ(a.summary, b.summary);
  const nlohmann::json& l = a.summary["links"];
  EXPECT_GT(l["incomplete_table_decisions"].get<std::int64_t>(), 0);
  EXPECT_LE(l["row_age"]["max_ticks"].get<std::int64_t>(), 10);  // the default age limit
  EXPECT_GE(l["row_age"]["mean_ticks"].get<double>(), 3.0);       // never younger than the delay
  // Another seed loses other samples.
  Scenario other = s;
  other.links->seed = 54321;
  EXPECT_NE(run_once(other, "other").trajectory, a.trajectory);
}

TEST(DelayedLinks, EveryRowUsedHasExactlyTheDelayAsAge) {
  Scenario s = load_scenario("paper_fig5", {{"t_end", "3"}});
  s.links = LinkParams{0.0, 2, std::numeric_limits<double>::infinity(), 0};
  const RunOut r = run_once(s, "delay");
  const nlohmann::json& l = r.summary["links"];
  EXPECT_EQ(l["row_age"]["max_ticks"], 2);
  EXPECT_EQ(l["row_age"]["mean_ticks"], 2.0);
  // Ticks 0 and 1: nothing has arrived yet, every table is the UAV's own row alone.
  const auto n = static_cast<std::int64_t>(s.uavs.size());
  EXPECT_EQ(l["incomplete_table_decisions"], 2 * n);
  EXPECT_EQ(l["row_age"]["rows"], (r.ticks.size() - 2) * n * (n - 1));
}

TEST(DelayedLinks, BeyondTheAgeLimitNobodyIsInAnybodysTable) {
  Scenario s = load_scenario("paper_fig5", {{"t_end", "1"}});
  s.links = LinkParams{0.0, 5, std::numeric_limits<double>::infinity(), 0};
  s.params.row_age_limit = 0.04;  // 4 ticks < the delay
  const RunOut r = run_once(s, "old");
  const nlohmann::json& l = r.summary["links"];
  EXPECT_EQ(l["row_age"]["rows"], 0);
  EXPECT_EQ(l["incomplete_table_decisions"], l["decisions"]);
  for (const auto& t : l["final_tables"]) EXPECT_EQ(t["table"].size(), 1u);
}

}  // namespace
}  // namespace swarm
