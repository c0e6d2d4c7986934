// judge_duplicate: the joining agent's verdict on whether its uav id is already flown.
#include "agent/duplicate_check.hpp"

#include <gtest/gtest.h>

namespace swarm::middleware {
namespace {

using Clock = DuplicateEvidence::Clock;
using Kind = DuplicateVerdict::Kind;
using std::chrono::milliseconds;

// Agent started at t0; lease 1 s: check 1 s, dead dropped by 1.8 s, join timeout 30 s.
const Clock::time_point t0{};
const DuplicateDeadlines kDeadlines{t0 + milliseconds(1000), t0 + milliseconds(1800),
                                    t0 + milliseconds(30000)};

DuplicateEvidence started_run() {
  DuplicateEvidence e;
  e.uav_id = 2;
  e.run_started = true;
  return e;
}

TEST(DuplicateCheck, AReadyAgentWithTheIdIsRefusedAtOnce) {
  DuplicateEvidence e = started_run();
  e.ready_seen = true;
  const auto v = judge_duplicate(e, kDeadlines, t0 + milliseconds(5));
  EXPECT_EQ(v.kind, Kind::kRefuse);
  EXPECT_NE(v.why.find("READY"), std::string::npos);
}

TEST(DuplicateCheck, WaitsTheCheckPeriodBeforeJoining) {
  DuplicateEvidence e;
  e.uav_id = 2;  // gathering agents, nothing seen
  EXPECT_EQ(judge_duplicate(e, kDeadlines, t0 + milliseconds(999)).kind, Kind::kWait);
  EXPECT_EQ(judge_duplicate(e, kDeadlines, t0 + milliseconds(1000)).kind, Kind::kJoin);
}

// The CI failure this unit exists for: on a loaded host the duplicate had matched neither the
// live agent nor the sim's TickInfo writer after 1 s, took "no TickInfo" for "no run yet",
// joined, and flew beside the live agent.
TEST(DuplicateCheck, UnderWayWithoutATickYetKeepsWaiting) {
  const DuplicateEvidence e = started_run();
  EXPECT_EQ(judge_duplicate(e, kDeadlines, t0 + milliseconds(1000)).kind, Kind::kWait);
  EXPECT_EQ(judge_duplicate(e, kDeadlines, t0 + milliseconds(29999)).kind, Kind::kWait);
  // A sim that never ticks: the tick protocol reports it, not the duplicate check.
  EXPECT_EQ(judge_duplicate(e, kDeadlines, t0 + milliseconds(30000)).kind, Kind::kJoin);
}

TEST(DuplicateCheck, InTheRosterOfAFreshTickIsRefused) {
  DuplicateEvidence e = started_run();
  e.roster_tick = 1008;
  e.in_roster = true;
  e.roster_at = t0 + milliseconds(2500);  // after a dead agent would have been dropped
  const auto v = judge_duplicate(e, kDeadlines, t0 + milliseconds(2500));
  EXPECT_EQ(v.kind, Kind::kRefuse);
  EXPECT_NE(v.why.find("roster of tick 1008"), std::string::npos) << v.why;
}

TEST(DuplicateCheck, ARestartedAgentWaitsUntilItsDeadPredecessorIsDropped) {
  DuplicateEvidence e = started_run();
  e.roster_tick = 500;
  e.in_roster = true;  // the sim still counts on the agent that died
  e.roster_at = t0 + milliseconds(1200);
  EXPECT_EQ(judge_duplicate(e, kDeadlines, t0 + milliseconds(1200)).kind, Kind::kWait);
  e.roster_tick = 501;  // the sim dropped it: rejoin
  e.in_roster = false;
  e.roster_at = t0 + milliseconds(1500);
  EXPECT_EQ(judge_duplicate(e, kDeadlines, t0 + milliseconds(1500)).kind, Kind::kJoin);
}

TEST(DuplicateCheck, ASimStuckWithADeadAgentInTheRosterLetsTheJoinerGoAtTheJoinTimeout) {
  DuplicateEvidence e = started_run();
  e.roster_tick = 500;
  e.in_roster = true;
  e.roster_at = t0 + milliseconds(1200);  // and no tick since
  EXPECT_EQ(judge_duplicate(e, kDeadlines, t0 + milliseconds(29000)).kind, Kind::kWait);
  EXPECT_EQ(judge_duplicate(e, kDeadlines, t0 + milliseconds(30000)).kind, Kind::kJoin);
}

TEST(DuplicateCheck, AFinishedRunIsNoReasonToRefuse) {
  DuplicateEvidence e = started_run();
  e.run_finished = true;
  EXPECT_EQ(judge_duplicate(e, kDeadlines, t0 + milliseconds(1000)).kind, Kind::kJoin);
}

}  // namespace
}  // namespace swarm::middleware
