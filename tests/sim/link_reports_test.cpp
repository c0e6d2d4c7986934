// The agents' reported tables as the decisions of summary.json "links" (sim/link_reports).
#include "sim/link_reports.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace swarm {
namespace {

TEST(LinkReports, ATableOfExactlyTheActiveUavsIsComplete) {
  const std::vector<int> active{1, 2, 3};
  ReportedTable r{2, 1, Assignment{{{1, 0}, {2, 1}, {3, -1}}}, 2, 0, 3, 2};
  const LinkDecision d = to_decision(r, active);
  EXPECT_EQ(d.uav_id, 2);
  EXPECT_TRUE(d.complete);
  EXPECT_EQ(d.assignment.entries.size(), 3u);
  EXPECT_EQ(d.rows_used, 2);
  EXPECT_EQ(d.age_sum, 3);
  EXPECT_EQ(d.age_max, 2);
}

TEST(LinkReports, AMissingOrAnExtraUavMakesItIncomplete) {
  const std::vector<int> active{1, 2, 3};
  EXPECT_FALSE(to_decision({2, 1, Assignment{{{1, 0}, {2, 1}}}, 1, 1, 0, 0}, active).complete);
  // A stale row of UAV 4, which has left: nothing missing, and still not the swarm's table.
  EXPECT_FALSE(
      to_decision({2, 1, Assignment{{{1, 0}, {2, 1}, {3, -1}, {4, 2}}}, 3, 0, 9, 5}, active).complete);
}

TEST(LinkReports, WithoutAnAssignmentOnlyItsOwnTargetIsKnown) {
  const std::vector<int> active{1, 2};
  const LinkDecision d = to_decision({1, 0, Assignment{}, 1, 0, -4, -1}, active);
  ASSERT_EQ(d.assignment.entries.size(), 1u);
  EXPECT_EQ(d.assignment.entries[0].uav_id, 1);
  EXPECT_EQ(d.assignment.entries[0].target_index, 0);
  EXPECT_TRUE(d.complete);     // no member reported missing
  EXPECT_EQ(d.age_sum, 0);     // a negative report counts as 0
  EXPECT_FALSE(to_decision({1, 0, Assignment{}, 0, 1, 0, 0}, active).complete);
}

}  // namespace
}  // namespace swarm
