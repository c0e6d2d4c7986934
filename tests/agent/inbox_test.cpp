// Inbox: the verdict on every row and pose an agent receives (accept / keep early / hold for
// the owner / replay / refuse with a reason) and what is stored.
#include "agent/inbox.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace swarm::middleware {
namespace {

const SenderKey kA{1};
const SenderKey kB{2};
const SenderKey kC{3};

Inbox::Config config(bool lockstep = true) {
  Inbox::Config c;
  c.self_id = 1;
  c.known_ids = {1, 2, 3};
  c.num_targets = 2;
  c.lockstep = lockstep;
  return c;
}

RowSample row(int uav, std::int64_t tick, double d0 = 1.0) {
  RowSample s;
  s.tick = tick;
  s.row.uav_id = uav;
  s.row.gamma = {1.0, 2.0, 3.0};
  s.row.distances = {d0, 2.0};
  return s;
}

PoseSample pose(int uav, std::int64_t tick) {
  PoseSample s;
  s.tick = tick;
  s.body.id = uav;
  s.body.p = {1.0, 2.0, 3.0};
  s.body.gamma = {1.0, 2.0, 3.0};
  return s;
}

// An inbox at tick k (announced, in the roster), with kB owning UAV 2.
Inbox running_at(std::int64_t k, bool lockstep = true) {
  Inbox in(config(lockstep));
  in.set_owner(2, kB);
  in.announce(k);
  in.begin_tick(k);
  in.joined_roster();
  return in;
}

TEST(Inbox, AcceptsARowOfTheCurrentTickAndStoresIt) {
  Inbox in = running_at(10);
  const Decision d = in.offer_row(row(2, 10), kB);
  EXPECT_EQ(d.verdict, Verdict::kAccepted);
  EXPECT_EQ(d.reason, Reason::kNone);
  ASSERT_NE(in.row(10, 2), nullptr);
  EXPECT_EQ(in.row(10, 2)->distances, (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(in.stats().rows_received, 1u);
  EXPECT_EQ(in.row(11, 2), nullptr);
}

TEST(Inbox, RefusesBadContentWithItsReasonAndCountsIt) {
  Inbox in = running_at(10);
  std::vector<Refusal> seen;
  in.set_refusal_observer([&](const Refusal& r) { seen.push_back(r); });
  EXPECT_EQ(in.offer_row(row(9, 10), kB).reason, Reason::kUnknownId);
  RowSample short_row = row(2, 10);
  short_row.row.distances.pop_back();
  EXPECT_EQ(in.offer_row(short_row, kB).reason, Reason::kWrongDistanceCount);
  EXPECT_EQ(in.offer_row(row(2, 10, std::nan("")), kB).reason, Reason::kNonFinite);
  EXPECT_EQ(in.offer_row(row(2, 10, -1.0), kB).reason, Reason::kNegativeDistance);
  EXPECT_EQ(in.offer_row(row(2, 9), kB).reason, Reason::kStaleTick);
  EXPECT_EQ(in.offer_row(row(2, 11 + TickWindow::kEarlyWindowTicks + 1), kB).reason,
            Reason::kFutureTick);
  EXPECT_EQ(in.offer_row(row(1, 10), kB).reason, Reason::kNotOwner);  // speaking for us
  EXPECT_EQ(in.offer_row(row(2, -1), kB).reason, Reason::kInvalidTick);
  const InboxStats& st = in.stats();
  EXPECT_EQ(st.rejected_unknown_id, 1u);
  EXPECT_EQ(st.rejected_malformed, 2u);
  EXPECT_EQ(st.rejected_nonfinite, 1u);
  EXPECT_EQ(st.rejected_stale_tick, 1u);
  EXPECT_EQ(st.rejected_future_tick, 1u);
  EXPECT_EQ(st.rejected_not_owner, 1u);
  EXPECT_EQ(st.rows_received, 0u);
  ASSERT_EQ(seen.size(), 7u);  // the negative tick is not counted
  EXPECT_STREQ(seen[0].topic, "TargetDistances");
  EXPECT_EQ(seen[4].tick, 9);
  EXPECT_STREQ(to_string(seen[4].reason), "stale tick");
}

TEST(Inbox, KeepsARowAheadOfTheAnnouncementUntilItsTickIsAnnounced) {
  Inbox in = running_at(10);
  EXPECT_EQ(in.offer_row(row(2, 13), kB).verdict, Verdict::kKeptEarly);
  EXPECT_EQ(in.row(13, 2), nullptr);
  in.announce(11);  // newest usable 12: still early
  EXPECT_EQ(in.row(13, 2), nullptr);
  in.announce(12);
  ASSERT_NE(in.row(13, 2), nullptr);
  EXPECT_EQ(in.stats().rows_received, 1u);
}

TEST(Inbox, DropsTheOldestKeptEarlySampleAsFutureWhenFull) {
  Inbox in = running_at(10);
  for (std::size_t i = 0; i < Inbox::kMaxEarly + 1; ++i) {
    EXPECT_EQ(in.offer_row(row(2, 13), kB).verdict, Verdict::kKeptEarly);
  }
  EXPECT_EQ(in.stats().rejected_future_tick, 1u);
}

TEST(Inbox, HoldsARowFromANewSenderUntilTheSimNamesItTheOwner) {
  Inbox in = running_at(10);
  const Decision d = in.offer_row(row(2, 10), kC);  // kB owns 2; kC is its restarted agent
  EXPECT_EQ(d.verdict, Verdict::kHeldForOwner);
  EXPECT_EQ(d.reason, Reason::kNotOwner);
  EXPECT_EQ(in.stats().rejected_not_owner, 1u);
  EXPECT_EQ(in.row(10, 2), nullptr);
  EXPECT_EQ(in.set_owners({{2, kC}}), 1u);  // the sim's RunStatus names kC
  EXPECT_NE(in.row(10, 2), nullptr);
  // The old owner is refused (and held) from now on.
  EXPECT_EQ(in.offer_row(row(2, 11), kB).verdict, Verdict::kHeldForOwner);
  EXPECT_EQ(in.stats().rejected_not_owner, 2u);
}

// Before the sim's RunStatus names an owner nothing of that UAV is used, and nothing is
// counted: a row may overtake the RunStatus. Held samples never claimed are counted once
// they are dropped (bounded per sender, and in senders).
TEST(Inbox, HoldsUncountedWhileNoOwnerIsKnownAndCountsWhatIsDropped) {
  Inbox in(config());
  EXPECT_EQ(in.offer_row(row(3, 0), kA).verdict, Verdict::kHeldForOwner);
  EXPECT_EQ(in.offer_pose(pose(3, 0), kA).verdict, Verdict::kHeldForOwner);
  EXPECT_EQ(in.row(0, 3), nullptr);
  EXPECT_EQ(in.stats().rejected_not_owner, 0u);
  EXPECT_EQ(in.set_owners({{2, kB}, {3, kA}}), 2u);
  EXPECT_NE(in.row(0, 3), nullptr);
  EXPECT_NE(in.pose(0, 3), nullptr);

  Inbox lost(config());  // UAV 3 has no owner (its agent lost): a stranger's rows pile up
  for (std::size_t i = 0; i < Inbox::kMaxHeldPerSender + 2; ++i) lost.offer_row(row(3, 0), kC);
  EXPECT_EQ(lost.stats().rejected_not_owner, 2u);
  for (std::size_t b = 10; b < 10 + Inbox::kMaxHeldSenders; ++b) lost.offer_row(row(3, 0), SenderKey{static_cast<std::uint8_t>(b)});
  EXPECT_EQ(lost.stats().rejected_not_owner, 3u);  // kC and 63 more held, the 65th refused
}

TEST(Inbox, OwnersAreExactlyTheSimsTable) {
  Inbox in = running_at(10);
  in.set_owners({{3, kC}});  // UAV 2's agent lost: no owner of 2 any more
  EXPECT_EQ(in.offer_row(row(2, 10), kB).verdict, Verdict::kHeldForOwner);
  EXPECT_EQ(in.offer_row(row(3, 10), kC).verdict, Verdict::kAccepted);
  EXPECT_EQ(in.offer_row(row(3, 10), kB).verdict, Verdict::kHeldForOwner);
  EXPECT_EQ(in.stats().rejected_not_owner, 1u);  // only the one for an owned UAV
}

TEST(Inbox, PosesOfAnOlderTickFromTheirOwnerAreAReplay) {
  Inbox in = running_at(10);
  const Decision d = in.offer_pose(pose(2, 8), kB);
  EXPECT_EQ(d.verdict, Verdict::kReplay);
  EXPECT_EQ(in.stats().poses_replayed, 1u);
  EXPECT_EQ(in.offer_pose(pose(2, 8), kC).reason, Reason::kStaleTick);  // not from the owner
  EXPECT_EQ(in.offer_pose(pose(2, 10), kB).verdict, Verdict::kAccepted);
  ASSERT_NE(in.pose(10, 2), nullptr);
  EXPECT_EQ(in.pose(10, 2)->p, Eigen::Vector3d(1.0, 2.0, 3.0));
}

TEST(Inbox, RefusesBadPoses) {
  Inbox in = running_at(10);
  PoseSample bad = pose(2, 10);
  bad.theta = std::numeric_limits<double>::infinity();
  EXPECT_EQ(in.offer_pose(bad, kB).reason, Reason::kNonFinite);
  EXPECT_EQ(in.offer_pose(pose(1, 10), kB).reason, Reason::kNotOwner);
  EXPECT_EQ(in.offer_pose(pose(7, 10), kB).reason, Reason::kUnknownId);
}

TEST(Inbox, BeginTickForgetsOlderTicks) {
  Inbox in = running_at(10);
  in.offer_row(row(2, 11), kB);
  in.offer_row(row(2, 10), kB);
  in.begin_tick(11);
  EXPECT_EQ(in.row(10, 2), nullptr);
  EXPECT_NE(in.row(11, 2), nullptr);
}

TEST(Inbox, RealtimeKeepsTheNewestRowPerUav) {
  Inbox in = running_at(10, false);
  in.offer_row(row(2, 11, 5.0), kB);
  in.offer_row(row(2, 9, 7.0), kB);  // older: accepted (realtime) but not newer
  ASSERT_NE(in.row(0, 2), nullptr);
  EXPECT_EQ(in.row(0, 2)->distances[0], 5.0);
  EXPECT_EQ(in.stats().rows_received, 2u);
}

TEST(Inbox, RealtimeTellsTheTickOfTheNewestSampleForTheAgeRule) {
  Inbox in = running_at(10, false);
  EXPECT_EQ(in.newest_row_tick(2), -1);
  EXPECT_EQ(in.newest_pose_tick(2), -1);
  in.offer_row(row(2, 9), kB);
  in.offer_row(row(2, 11), kB);
  in.offer_row(row(2, 8), kB);  // older: the newest stays
  EXPECT_EQ(in.newest_row_tick(2), 11);
  EXPECT_EQ(in.newest_row_tick(3), -1);
  Inbox lockstep = running_at(10);
  lockstep.offer_row(row(2, 10), kB);
  EXPECT_EQ(lockstep.newest_row_tick(2), -1);  // lockstep: by tick, no age rule
}

}  // namespace
}  // namespace swarm::middleware
