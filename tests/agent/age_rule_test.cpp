// AgeRule (MODEL.md §9): which row and pose of another UAV a decision at tick k uses, and the
// ages it counts — lockstep the tick's own samples, realtime the newest within A ticks.
#include "agent/age_rule.hpp"

#include <gtest/gtest.h>

namespace swarm::middleware {
namespace {

const SenderKey kB{2};
const SenderKey kC{3};
constexpr std::int64_t kA = 10;  // [ticks] the age limit

Inbox inbox_at(std::int64_t announced, std::int64_t k, bool lockstep) {
  Inbox::Config c;
  c.self_id = 1;
  c.known_ids = {1, 2, 3};
  c.num_targets = 1;
  c.lockstep = lockstep;
  Inbox in(c);
  in.set_owner(2, kB);
  in.set_owner(3, kC);
  in.announce(announced);
  in.begin_tick(k);
  in.joined_roster();
  return in;
}

RowSample row(int uav, std::int64_t tick, double x = 0.0) {
  RowSample s;
  s.tick = tick;
  s.row.uav_id = uav;
  s.row.gamma = {x, 0.0, 20.0};
  s.row.distances = {1.0};
  s.body = {x, -1.0, 20.0};
  return s;
}

PoseSample pose(int uav, std::int64_t tick, double x) {
  PoseSample s;
  s.tick = tick;
  s.body.id = uav;
  s.body.p = {x, -1.0, 20.0};
  s.body.gamma = {x, 0.0, 20.0};
  return s;
}

TEST(AgeRule, LockstepUsesTheTicksRowWithAgeZeroAndWaitsForAMissingOne) {
  Inbox in = inbox_at(50, 50, true);
  ASSERT_EQ(in.offer_row(row(2, 50), kB).verdict, Verdict::kAccepted);
  const AgeRule rule(true, kA);
  TableUse use;
  EXPECT_NE(rule.row(in, 50, 2, use), nullptr);
  EXPECT_EQ(rule.row(in, 50, 3, use), nullptr);  // not here yet
  EXPECT_EQ(use.rows, 1);
  EXPECT_EQ(use.age_sum, 0);
  EXPECT_EQ(use.age_max, 0);
}

TEST(AgeRule, RealtimeUsesTheNewestRowUpToTheLimitAndCountsItsAge) {
  Inbox in = inbox_at(50, 50, false);
  ASSERT_EQ(in.offer_row(row(2, 43), kB).verdict, Verdict::kAccepted);
  ASSERT_EQ(in.offer_row(row(3, 40), kC).verdict, Verdict::kAccepted);
  const AgeRule rule(false, kA);
  TableUse use;
  EXPECT_NE(rule.row(in, 50, 2, use), nullptr);  // age 7
  EXPECT_NE(rule.row(in, 50, 3, use), nullptr);  // age 10 = A: still in
  EXPECT_EQ(use.rows, 2);
  EXPECT_EQ(use.age_sum, 17);
  EXPECT_EQ(use.age_max, 10);
  TableUse later;
  EXPECT_EQ(rule.row(in, 51, 3, later), nullptr);  // age 11 > A: out of the table, not counted
  EXPECT_EQ(later.rows, 0);
  EXPECT_EQ(later.age_max, 0);
}

TEST(AgeRule, RealtimeRowAlreadyATickAheadHasAgeZero) {
  Inbox in = inbox_at(51, 50, false);
  ASSERT_EQ(in.offer_row(row(2, 51), kB).verdict, Verdict::kAccepted);
  const AgeRule rule(false, kA);
  TableUse use;
  EXPECT_NE(rule.row(in, 50, 2, use), nullptr);
  EXPECT_EQ(use.age_max, 0);
}

TEST(AgeRule, RealtimePoseIsTheNewerOfThePoseAndTheBodyTheNewestRowCarried) {
  Inbox in = inbox_at(50, 50, false);
  ASSERT_EQ(in.offer_pose(pose(2, 45, 5.0), kB).verdict, Verdict::kAccepted);
  AgeRule rule(false, kA);
  const NeighbourBody* body = rule.pose(in, 50, 2);
  ASSERT_NE(body, nullptr);
  EXPECT_EQ(body->p.x(), 5.0);  // the pose: no row body yet

  rule.note_row(row(2, 48, 8.0));
  body = rule.pose(in, 50, 2);
  ASSERT_NE(body, nullptr);
  EXPECT_EQ(body->id, 2);
  EXPECT_EQ(body->p.x(), 8.0);  // the row's body is newer
  EXPECT_EQ(body->gamma.x(), 8.0);

  rule.note_row(row(2, 44, 4.0));  // an older row never replaces the newest
  EXPECT_EQ(rule.pose(in, 50, 2)->p.x(), 8.0);

  EXPECT_NE(rule.pose(in, 58, 2), nullptr);  // 58 - 48 = A
  EXPECT_EQ(rule.pose(in, 59, 2), nullptr);  // beyond A: out of the repulsion sum
  EXPECT_EQ(rule.pose(in, 50, 3), nullptr);  // nothing of UAV 3
}

TEST(AgeRule, RealtimePoseFromARowAloneWhenNoPoseArrived) {
  Inbox in = inbox_at(50, 50, false);
  AgeRule rule(false, kA);
  EXPECT_EQ(rule.pose(in, 50, 3), nullptr);
  rule.note_row(row(3, 49, 3.0));
  const NeighbourBody* body = rule.pose(in, 50, 3);
  ASSERT_NE(body, nullptr);
  EXPECT_EQ(body->p.x(), 3.0);
}

TEST(AgeRule, LockstepPoseIsTheTicksPoseOnly) {
  Inbox in = inbox_at(50, 50, true);
  AgeRule rule(true, kA);
  rule.note_row(row(2, 50, 8.0));  // not used in lockstep
  EXPECT_EQ(rule.pose(in, 50, 2), nullptr);
  ASSERT_EQ(in.offer_pose(pose(2, 50, 5.0), kB).verdict, Verdict::kAccepted);
  ASSERT_NE(rule.pose(in, 50, 2), nullptr);
  EXPECT_EQ(rule.pose(in, 50, 2)->p.x(), 5.0);
}

}  // namespace
}  // namespace swarm::middleware
