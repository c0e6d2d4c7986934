#include "agent/pose_recipients.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace swarm::middleware {
namespace {

using Ids = std::vector<int>;

TEST(PoseRecipients, StartsEmptyAndGrowsAtOnce) {
  PoseRecipients r(3);
  EXPECT_TRUE(r.recipients().empty());
  EXPECT_FALSE(r.update(0, Ids{}).has_value());  // nothing to change
  const auto first = r.update(1, Ids{5, 2, 2});
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(*first, (Ids{2, 5}));
  EXPECT_FALSE(r.update(2, Ids{2, 5}).has_value());
  const auto grown = r.update(3, Ids{7});
  ASSERT_TRUE(grown.has_value());
  EXPECT_EQ(*grown, (Ids{2, 5, 7}));  // 2 and 5 are still held
  EXPECT_EQ(r.changes(), 2u);
}

TEST(PoseRecipients, DropsAPeerOnlyAfterTheHold) {
  PoseRecipients r(3);
  ASSERT_TRUE(r.update(10, Ids{1, 2}).has_value());
  for (std::int64_t k = 11; k <= 12; ++k) EXPECT_FALSE(r.update(k, Ids{1}).has_value()) << k;
  EXPECT_FALSE(r.update(13, Ids{1}).has_value());  // 13 - 10 = 3: still held
  const auto dropped = r.update(14, Ids{1});       // 4 ticks without being a peer
  ASSERT_TRUE(dropped.has_value());
  EXPECT_EQ(*dropped, (Ids{1}));
}

TEST(PoseRecipients, AlwaysCoversTheTicksPeers) {
  PoseRecipients r(2);
  const std::vector<Ids> peers_by_tick = {{1}, {2}, {}, {3, 1}, {}, {}, {}, {4}};
  for (std::size_t k = 0; k < peers_by_tick.size(); ++k) {
    r.update(static_cast<std::int64_t>(k), peers_by_tick[k]);
    const Ids now = r.recipients();
    for (int p : peers_by_tick[k]) {
      EXPECT_TRUE(std::find(now.begin(), now.end(), p) != now.end()) << "tick " << k << " peer " << p;
    }
  }
  EXPECT_EQ(r.recipients(), (Ids{4}));  // 1 and 3 expired at tick 6, 2 at tick 4
}

TEST(PoseRecipients, ZeroHoldFollowsThePeersExactly) {
  PoseRecipients r(0);
  EXPECT_EQ(*r.update(0, Ids{1, 2}), (Ids{1, 2}));
  EXPECT_EQ(*r.update(1, Ids{2}), (Ids{2}));
  EXPECT_FALSE(r.update(2, Ids{2}).has_value());
}

TEST(PoseRecipients, RejectsANegativeHold) {
  EXPECT_THROW(PoseRecipients(-1), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::middleware
