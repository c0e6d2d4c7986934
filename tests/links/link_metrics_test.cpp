// What the summary reports about emulated links (MODEL.md §10.4), on hand-made ticks.
#include <gtest/gtest.h>

#include "common/link_metrics.hpp"

namespace swarm {
namespace {

Assignment make(std::initializer_list<std::pair<int, int>> entries) {
  Assignment a;
  for (const auto& [id, target] : entries) a.entries.push_back({id, target});
  return a;
}

LinkDecision decision(int id, Assignment a, bool complete = true) {
  LinkDecision d;
  d.uav_id = id;
  d.assignment = std::move(a);
  d.complete = complete;
  return d;
}

LinkTick tick(std::int64_t k, std::vector<LinkDecision> decisions, Assignment reference) {
  LinkTick t;
  t.k = k;
  t.t = 0.01 * static_cast<double>(k);
  t.decisions = std::move(decisions);
  t.reference = std::move(reference);
  t.num_targets = 2;
  return t;
}

TEST(LinkMetrics, DisagreementNeedsAUavInBothTables) {
  // Two halves that cannot hear each other: no common UAV, no disagreement.
  const LinkTick halves = tick(0, {decision(1, make({{1, 0}})), decision(2, make({{2, 0}}))},
                               make({{1, 0}, {2, 1}}));
  EXPECT_FALSE(has_disagreement(halves));
  // UAV 1's table gives 2 the centroid, UAV 2's gives it target 1.
  const LinkTick split = tick(0, {decision(1, make({{1, 0}, {2, kCentroid}})),
                                  decision(2, make({{1, 0}, {2, 1}}))},
                              make({{1, 0}, {2, 1}}));
  EXPECT_TRUE(has_disagreement(split));
}

TEST(LinkMetrics, SharedAndUnservedTargets) {
  const LinkTick both = tick(0, {decision(1, make({{1, 0}})), decision(2, make({{2, 0}}))},
                             make({{1, 0}, {2, 1}}));
  const LinkConflicts c = find_conflicts(both);
  EXPECT_EQ(c.shared, 1);    // target 0: both fly to it
  EXPECT_EQ(c.unserved, 1);  // target 1: the reference gives it to 2, nobody flies to it
  // A target the reference leaves free is not unserved.
  const LinkTick free = tick(0, {decision(1, make({{1, 0}}))}, make({{1, 0}}));
  EXPECT_EQ(find_conflicts(free).unserved, 0);
}

TEST(LinkMetrics, SummaryCountsAndSettledTime) {
  LinkMetrics m(LinkParams{0.25, 2, 80.0, 9}, 10, 0.01);
  const Assignment ref = make({{1, 0}, {2, 1}});
  LinkDecision d1 = decision(1, make({{1, 0}}), false);
  d1.rows_used = 0;
  LinkDecision d2 = decision(2, make({{2, 0}}), false);
  m.observe(tick(0, {d1, d2}, ref));  // shared + unserved
  LinkDecision e1 = decision(1, make({{1, 0}, {2, 1}}));
  e1.rows_used = 1;
  e1.age_sum = 2;
  e1.age_max = 2;
  LinkDecision e2 = decision(2, make({{1, 0}, {2, 1}}));
  e2.rows_used = 1;
  e2.age_sum = 4;
  e2.age_max = 4;
  m.observe(tick(1, {e1, e2}, ref));
  m.observe(tick(2, {e1, e2}, ref));
  const nlohmann::json s = m.summary();
  EXPECT_EQ(s["decisions"], 6);
  EXPECT_EQ(s["incomplete_table_decisions"], 2);
  EXPECT_EQ(s["conflict_ticks"], 1);
  EXPECT_EQ(s["shared_target_ticks"], 1);
  EXPECT_EQ(s["unserved_target_ticks"], 1);
  EXPECT_EQ(s["off_reference_ticks"], 1);
  EXPECT_EQ(s["disagreement_ticks"], 0);
  EXPECT_DOUBLE_EQ(s["settled_t"].get<double>(), 0.01);
  EXPECT_EQ(s["row_age"]["rows"], 4);
  EXPECT_DOUBLE_EQ(s["row_age"]["mean_ticks"].get<double>(), 3.0);
  EXPECT_EQ(s["row_age"]["max_ticks"], 4);
  EXPECT_EQ(s["range_m"], 80.0);
  EXPECT_EQ(s["final_tables"][1]["table"], nlohmann::json({1, 2}));
}

// A UAV without a decision at the last tick (a fault; realtime: its last control late) keeps
// the table of its last decision in final_tables.
TEST(LinkMetrics, AFinalTableIsThatOfEachUavsLastDecision) {
  LinkMetrics m(LinkParams{}, 10, 0.01);
  const Assignment ref = make({{1, 0}, {2, 1}});
  m.observe(tick(0, {decision(1, make({{1, 0}, {2, 1}})), decision(2, make({{2, 1}}))}, ref));
  m.observe(tick(1, {decision(1, make({{1, 0}}))}, ref));
  const nlohmann::json s = m.summary();
  ASSERT_EQ(s["final_tables"].size(), 2u);
  EXPECT_EQ(s["final_tables"][0]["uav"], 1);
  EXPECT_EQ(s["final_tables"][0]["table"], nlohmann::json({1}));
  EXPECT_EQ(s["final_tables"][1]["uav"], 2);
  EXPECT_EQ(s["final_tables"][1]["table"], nlohmann::json({2}));
}

TEST(LinkMetrics, NotSettledWhenTheLastTickConflicts) {
  LinkMetrics m(LinkParams{}, 10, 0.01);
  m.observe(tick(0, {decision(1, make({{1, 0}})), decision(2, make({{2, 0}}))},
                 make({{1, 0}, {2, 1}})));
  const nlohmann::json s = m.summary();
  EXPECT_TRUE(s["settled_t"].is_null());
  EXPECT_TRUE(s["range_m"].is_null());
}

}  // namespace
}  // namespace swarm
