// The shipped range_split scenario (issue 14): a 200 m range splits four UAVs into two
// pairs that never hear each other; each pair assigns on its own table, and every target
// is still served once.
#include <gtest/gtest.h>

#include <set>

#include "sim/in_process_run.hpp"
#include "tests/support/test_dir.hpp"

namespace swarm {
namespace {

TEST(RangeSplit, BothHalvesAssignOnTheirOwn) {
  const Scenario s = load_scenario("range_split");
  ASSERT_TRUE(s.links.has_value());
  const swarm::testing::TestDir dir;
  RunRecorder recorder(s, dir.path(), 100);
  double min_between_halves = 1e300;
  run_in_process(s, recorder, nullptr, {}, [&](const TickRecord& r) {
    for (const UavTickRecord& a : r.uavs) {
      for (const UavTickRecord& b : r.uavs) {
        if ((a.id <= 2) == (b.id <= 2)) continue;
        min_between_halves =
            std::min(min_between_halves, (body_position(a.x) - body_position(b.x)).norm());
      }
    }
  });
  const nlohmann::json summary = recorder.finish();
  // The halves were never within range of each other.
  EXPECT_GT(min_between_halves, s.links->range_m);

  const nlohmann::json& l = summary["links"];
  // Every decision was taken on an incomplete table: nobody ever heard the other pair ...
  EXPECT_EQ(l["incomplete_table_decisions"], l["decisions"]);
  for (const auto& t : l["final_tables"]) {
    const int id = t["uav"].get<int>();
    EXPECT_EQ(t["table"], id <= 2 ? nlohmann::json({1, 2}) : nlohmann::json({3, 4})) << id;
  }
  // ... and yet nobody disagrees, no target is shared or left, and it settles.
  EXPECT_EQ(l["disagreement_ticks"], 0);
  EXPECT_EQ(l["conflict_ticks"], 0);
  EXPECT_FALSE(l["settled_t"].is_null());
  EXPECT_GT(l["row_age"]["mean_ticks"].get<double>(), 1.0);  // the 1-tick delay plus losses

  EXPECT_EQ(summary["status"], "completed");
  EXPECT_FALSE(summary["collision"].get<bool>());
  std::set<int> served;
  for (const auto& u : summary["uavs"]) {
    const int id = u["id"].get<int>();
    const int target = u["final_assignment"].get<int>();
    EXPECT_EQ(id <= 2, target == 1 || target == 2) << "uav " << id << " flies to " << target;
    served.insert(target);
    EXPECT_LT(u["final_error_xy"].get<double>(), s.params.converge_tol) << id;
  }
  EXPECT_EQ(served, (std::set<int>{1, 2, 3, 4}));
}

}  // namespace
}  // namespace swarm
