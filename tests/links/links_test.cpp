// The link model (MODEL.md §10.1) and the age rule with a receiver's table (§9).
#include <gtest/gtest.h>

#include <limits>
#include <set>

#include "common/links.hpp"

namespace swarm {
namespace {

TEST(LinkDraw, IsAPureFunctionOfItsArgumentsInTheUnitInterval) {
  EXPECT_EQ(link_draw(7, 1, 2, 100, LinkKind::kRow), link_draw(7, 1, 2, 100, LinkKind::kRow));
  std::set<double> distinct{link_draw(7, 1, 2, 100, LinkKind::kRow),
                            link_draw(8, 1, 2, 100, LinkKind::kRow),
                            link_draw(7, 2, 1, 100, LinkKind::kRow),
                            link_draw(7, 1, 3, 100, LinkKind::kRow),
                            link_draw(7, 1, 2, 101, LinkKind::kRow),
                            link_draw(7, 1, 2, 100, LinkKind::kPose),
                            link_draw(7, 1, 2, 100, LinkKind::kStatus)};
  EXPECT_EQ(distinct.size(), 7u);
  for (double d : distinct) {
    EXPECT_GE(d, 0.0);
    EXPECT_LT(d, 1.0);
  }
}

TEST(LinkModel, LossFractionMatchesTheProbability) {
  const LinkModel m(LinkParams{0.3, 0, std::numeric_limits<double>::infinity(), 42});
  int lost = 0, n = 0;
  for (int s = 0; s < 20; ++s) {
    for (int r = 0; r < 20; ++r) {
      for (std::int64_t k = 0; k < 250; ++k, ++n) {
        if (!m.survives(s, r, k, LinkKind::kRow)) ++lost;
      }
    }
  }
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.3, 0.01);
}

TEST(LinkModel, NoLossDeliversEverythingInRange) {
  const LinkModel m(LinkParams{0.0, 3, 100.0, 1});
  const Eigen::Vector3d a(0, 0, 20), b(60, 80, 20), c(60, 80.001, 20);
  for (std::int64_t k = 0; k < 1000; ++k) {
    ASSERT_TRUE(m.delivered(1, 2, k, LinkKind::kPose, a, b));  // exactly 100 m: in range
    ASSERT_FALSE(m.delivered(1, 2, k, LinkKind::kPose, a, c));
  }
  EXPECT_EQ(m.arrival_tick(10), 13);
  const LinkModel unlimited(LinkParams{});
  EXPECT_TRUE(unlimited.in_range(a, Eigen::Vector3d(1e9, 0, 0)));
}

TEST(AgeRule, UsableFromAgeZeroToTheLimitInclusive) {
  EXPECT_EQ(age_limit_ticks(0.1, 0.01), 10);
  EXPECT_EQ(age_limit_ticks(0.0, 0.01), 0);
  EXPECT_TRUE(usable(20, 20, 0));
  EXPECT_TRUE(usable(20, 10, 10));
  EXPECT_FALSE(usable(20, 9, 10));
  EXPECT_FALSE(usable(20, 21, 10));  // from the future: never
}

TEST(ReceiverTable, KeepsTheNewestSamplePerSenderSortedById) {
  ReceiverTable<int> t;
  t.offer(5, 10, 50);
  t.offer(2, 10, 20);
  t.offer(5, 8, 58);   // older: ignored
  t.offer(5, 10, 51);  // repeated: ignored
  t.offer(9, 3, 93);
  t.offer(2, 12, 22);  // newer: replaces
  ASSERT_EQ(t.entries().size(), 3u);
  EXPECT_EQ(t.entries()[0].sender, 2);
  EXPECT_EQ(t.entries()[0].sent_tick, 12);
  EXPECT_EQ(t.entries()[0].sample, 22);
  EXPECT_EQ(t.entries()[1].sender, 5);
  EXPECT_EQ(t.entries()[1].sample, 50);
  EXPECT_EQ(t.entries()[2].sender, 9);
  t.expire(13, 3);  // keeps sent_tick >= 10: sender 9 (tick 3) is out of the table
  ASSERT_EQ(t.entries().size(), 2u);
  EXPECT_EQ(t.entries()[1].sender, 5);
  t.expire(14, 3);
  ASSERT_EQ(t.entries().size(), 1u);
  EXPECT_EQ(t.entries()[0].sender, 2);
}

}  // namespace
}  // namespace swarm
