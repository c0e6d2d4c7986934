// distributed_summary: summary.json's "distributed" section from the sim's counters.
#include "sim/distributed_summary.hpp"

#include <algorithm>

#include <gtest/gtest.h>

namespace swarm {
namespace {

TEST(DistributedSummary, LatencyPercentilesMissedControlsAndCounters) {
  DistributedRunStats s;
  s.run_id = 0xabc;
  s.domain = 7;
  s.agents = 2;
  s.ticks = 10;
  s.wall_s = 2.0;
  for (int i = 10; i >= 1; --i) s.tick_latency_ms.push(i);  // any order
  s.losses.push_back({1, 4, 0.04, 0.8});
  s.missed_controls = {{1, 3}, {2, 0}};
  s.rejected_controls.future = 5;
  s.rejected_claims.second_seat = 2;
  const nlohmann::json j = distributed_summary(s);
  EXPECT_EQ(j["run_id"], 0xabc);
  EXPECT_EQ(j["domain"], 7);
  EXPECT_DOUBLE_EQ(j["ticks_per_s"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j["tick_latency_ms"]["p50"].get<double>(), 5.0);  // index 4 of 1..10
  EXPECT_DOUBLE_EQ(j["tick_latency_ms"]["p99"].get<double>(), 9.0);  // index 8
  EXPECT_DOUBLE_EQ(j["tick_latency_ms"]["max"].get<double>(), 10.0);
  ASSERT_EQ(j["losses"].size(), 1u);
  EXPECT_EQ(j["losses"][0]["uav"], 1);
  EXPECT_EQ(j["losses"][0]["tick"], 4);
  EXPECT_EQ(j["missed_controls"], 3);
  EXPECT_EQ(j["missed_controls_by_uav"], (nlohmann::json{{"1", 3}}));
  EXPECT_DOUBLE_EQ(j["missed_fraction"].get<double>(), 3.0 / 20.0);
  EXPECT_EQ(j["rejected_controls"]["future"], 5);
  EXPECT_EQ(j["rejected_controls"]["nonfinite"], 0);
  EXPECT_EQ(j["rejected_claims"], (nlohmann::json{{"unknown_id", 0}, {"taken", 0}, {"second_seat", 2}}));
}

TEST(DistributedSummary, TablesCountIncompleteDecisionsAndRowAges) {
  DistributedRunStats s;
  s.wall_s = 1.0;
  s.age_limit_ticks = 10;
  s.tables.add(true, 9, 0, 0);
  s.tables.add(false, 8, 12, 5);
  s.tables.add(true, 9, 9, 3);
  const nlohmann::json t = distributed_summary(s)["tables"];
  EXPECT_EQ(t["age_limit_ticks"], 10);
  EXPECT_EQ(t["decisions"], 3);
  EXPECT_EQ(t["incomplete_table_decisions"], 1);
  EXPECT_EQ(t["row_age"]["rows"], 26);
  EXPECT_DOUBLE_EQ(t["row_age"]["mean_ticks"].get<double>(), 21.0 / 26.0);
  EXPECT_EQ(t["row_age"]["max_ticks"], 5);
  // No decision: the mean is null, as in the links summary.
  EXPECT_TRUE(distributed_summary(DistributedRunStats{})["tables"]["row_age"]["mean_ticks"].is_null());
}

TEST(DistributedSummary, NoTicksNoLatency) {
  DistributedRunStats s;
  s.wall_s = 1.0;
  const nlohmann::json j = distributed_summary(s);
  EXPECT_EQ(j["tick_latency_ms"]["max"], 0.0);
  EXPECT_TRUE(j["losses"].is_array());
  EXPECT_TRUE(j["missed_controls_by_uav"].is_object());
  EXPECT_EQ(j["missed_fraction"], 0.0);
}

TEST(LatencyLog, BoundedReservoirExactMaxAndCount) {
  LatencyLog log;
  const std::uint64_t n = 3 * LatencyLog::kCapacity;
  for (std::uint64_t i = 0; i < n; ++i) log.push(static_cast<double>(i % 1000));
  log.push(5000.0);
  EXPECT_EQ(log.samples().size(), LatencyLog::kCapacity);  // bounded
  EXPECT_EQ(log.count(), n + 1);
  EXPECT_EQ(log.max(), 5000.0);
  // A uniform sample of 0..999: its median is near 500.
  std::vector<double> v = log.samples();
  std::sort(v.begin(), v.end());
  EXPECT_NEAR(v[v.size() / 2], 500.0, 20.0);
}

}  // namespace
}  // namespace swarm
