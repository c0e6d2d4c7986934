// The sim's verdict on a received Control (sim/control_check.hpp): content first, then the
// sender — so a bad sample from a non-owner is counted as what is wrong with it.
#include "sim/control_check.hpp"

#include <gtest/gtest.h>

#include <ostream>

namespace swarm {

// Failures show the verdict's name (found by ADL in the enum's namespace).
void PrintTo(ControlVerdict v, std::ostream* os) { *os << to_string(v); }

namespace {

// A well-formed control for the open tick 10, round 1, from the UAV's agent, with 3 targets.
ControlFacts good() {
  return {.known_id = true, .finite = true, .assigned_target = 2, .num_targets = 3, .tick = 10,
          .round = 1, .current_tick = 10, .current_round = 1, .from_owner = true};
}

TEST(ControlCheck, AWellFormedCurrentControlFromTheOwnerIsApplied) {
  EXPECT_EQ(check_control(good()), ControlVerdict::kApply);
  ControlFacts f = good();
  f.assigned_target = -1;  // the centroid
  EXPECT_EQ(check_control(f), ControlVerdict::kApply);
}

TEST(ControlCheck, EachContentDefectIsNamed) {
  ControlFacts f = good();
  f.known_id = false;
  EXPECT_EQ(check_control(f), ControlVerdict::kUnknownId);
  f = good();
  f.finite = false;
  EXPECT_EQ(check_control(f), ControlVerdict::kNonfinite);
  for (int target : {-2, 3}) {
    f = good();
    f.assigned_target = target;
    EXPECT_EQ(check_control(f), ControlVerdict::kMalformed) << target;
  }
  f = good();
  f.tick = 11;
  EXPECT_EQ(check_control(f), ControlVerdict::kFuture);
  f = good();
  f.round = 2;
  EXPECT_EQ(check_control(f), ControlVerdict::kFuture);
  f = good();
  f.tick = 9;
  f.round = 5;  // a later round of a closed tick is still a closed tick
  EXPECT_EQ(check_control(f), ControlVerdict::kLate);
  f = good();
  f.round = 0;
  EXPECT_EQ(check_control(f), ControlVerdict::kLate);
}

// The rule's point: the sender is looked at only for a sample that would otherwise be applied.
TEST(ControlCheck, ContentIsCheckedBeforeTheSender) {
  auto from_stranger = [](ControlFacts f) {
    f.from_owner = false;
    return check_control(f);
  };
  ControlFacts f = good();
  EXPECT_EQ(from_stranger(f), ControlVerdict::kNotOwner);
  f.tick = 3;  // stale and from a non-owner: late, as from the owner
  EXPECT_EQ(from_stranger(f), ControlVerdict::kLate);
  EXPECT_EQ(check_control(f), ControlVerdict::kLate);
  f = good();
  f.tick = 12;
  EXPECT_EQ(from_stranger(f), ControlVerdict::kFuture);
  f = good();
  f.finite = false;
  EXPECT_EQ(from_stranger(f), ControlVerdict::kNonfinite);
  f = good();
  f.assigned_target = 7;
  EXPECT_EQ(from_stranger(f), ControlVerdict::kMalformed);
  f = good();
  f.known_id = false;
  EXPECT_EQ(from_stranger(f), ControlVerdict::kUnknownId);
}

TEST(ControlCheck, VerdictNamesAreTheSummaryKeys) {
  EXPECT_STREQ(to_string(ControlVerdict::kNotOwner), "not_owner");
  EXPECT_STREQ(to_string(ControlVerdict::kUnknownId), "unknown_id");
  EXPECT_STREQ(to_string(ControlVerdict::kLate), "late");
}

}  // namespace
}  // namespace swarm

namespace swarm {
namespace {

TEST(ControlCheck, AMalformedTableAssignmentIsMalformed) {
  ControlFacts f = good();
  f.table_well_formed = false;
  EXPECT_EQ(check_control(f), ControlVerdict::kMalformed);
  f.from_owner = false;  // content first
  EXPECT_EQ(check_control(f), ControlVerdict::kMalformed);
}

TEST(ControlCheck, ATableAssignmentIsWellFormedOnlyAsTheAgentsSendIt) {
  const std::set<int> ids{1, 2, 5};
  auto ok = [&](std::vector<Assignment::Entry> e, int own = 2, int target = 0) {
    return table_assignment_well_formed(Assignment{std::move(e)}, own, target, ids, 3);
  };
  EXPECT_TRUE(ok({}));                                   // a policy that reports none
  EXPECT_TRUE(ok({{1, 1}, {2, 0}, {5, -1}}));
  EXPECT_TRUE(ok({{2, 0}}));                             // heard nobody
  EXPECT_FALSE(ok({{1, 1}, {5, 2}}));                    // without its own UAV
  EXPECT_FALSE(ok({{1, 1}, {2, 2}}));                    // its own entry is not what it flies to
  EXPECT_FALSE(ok({{2, 0}, {1, 1}}));                    // not by increasing id
  EXPECT_FALSE(ok({{2, 0}, {2, 0}}));                    // twice
  EXPECT_FALSE(ok({{2, 0}, {7, 1}}));                    // unknown id
  EXPECT_FALSE(ok({{1, 3}, {2, 0}}));                    // target out of range
  EXPECT_FALSE(ok({{1, -2}, {2, 0}}));
  EXPECT_FALSE(ok({{1, 0}, {2, 0}, {5, 0}, {6, 0}}));   // more entries than UAVs
}

}  // namespace
}  // namespace swarm
