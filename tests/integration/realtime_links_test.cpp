// Emulated links in a realtime swarm of processes (MODEL.md §10): each agent applies the
// scenario's `links:` to what it receives. range_split's 200 m range splits four UAVs into
// two pairs; each pair must assign the two targets near it on its own table. (Lockstep with
// links equals the in-process run: lockstep_equality_test.)
#include "tests/integration/swarm_test_support.hpp"

namespace swarm::testing {
namespace {

TEST(RealtimeLinks, ARangeLimitSplitsTheSwarmAndEachHalfAssignsOnItsOwn) {
  // Offset 14 is faults_test's realtime case: integration tests run one at a time (RUN_SERIAL).
  LocalSwarm swarm("links_realtime", test_domain(14));
  const std::vector<std::string> sets{short_runs() ? "t_end=3" : "t_end=8"};
  swarm.start_sim("range_split", sets, {"--quiet", "--mode", "realtime"});
  for (int id = 1; id <= 4; ++id) swarm.start_agent(id);
  const auto rc = swarm.wait_all(300s);
  ASSERT_TRUE(rc.has_value()) << "swarm-sim did not finish";
  ASSERT_EQ(*rc, 0) << read_file(swarm.dir() / "logs" / "sim.log");
  const nlohmann::json summary = swarm.summary();
  ASSERT_TRUE(summary.contains("links")) << summary.dump(2);
  const nlohmann::json& l = summary["links"];
  // Nobody ever heard the other pair: every decision was on a half table ...
  EXPECT_EQ(l["incomplete_table_decisions"], l["decisions"]);
  EXPECT_GT(l["decisions"].get<long>(), 0);
  ASSERT_EQ(l["final_tables"].size(), 4u);
  for (const auto& t : l["final_tables"]) {
    const int id = t["uav"].get<int>();
    EXPECT_EQ(t["table"], id <= 2 ? nlohmann::json({1, 2}) : nlohmann::json({3, 4})) << id;
  }
  // ... the 1-tick delay shows in the ages, the halves never disagree, and each UAV flies to
  // a target of its own half.
  EXPECT_GE(l["row_age"]["mean_ticks"].get<double>(), 1.0);
  EXPECT_EQ(l["disagreement_ticks"], 0);
  EXPECT_FALSE(summary["collision"].get<bool>());
  EXPECT_EQ(summary["status"], "completed");
  for (const auto& u : summary["uavs"]) {
    const int id = u["id"].get<int>();
    const int target = u["final_assignment"].get<int>();
    EXPECT_EQ(id <= 2, target == 1 || target == 2) << "uav " << id << " flies to " << target;
  }
}

}  // namespace
}  // namespace swarm::testing
