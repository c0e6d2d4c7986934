// judge_duplicate: the joining agent's verdict on whether its uav id is already flown.
#include "agent/duplicate_check.hpp"

#include <gtest/gtest.h>

namespace swarm::middleware {
namespace {

using Clock = DuplicateDeadlines::Clock;
using Kind = DuplicateVerdict::Kind;
using std::chrono::milliseconds;

// Agent started at t0; lease 0.5 s: check 1 s, dead dropped by 1.0 s, join timeout 30 s.
const Clock::time_point t0{};
const DuplicateDeadlines kDeadlines{t0 + milliseconds(1000), t0 + milliseconds(1000),
                                    t0 + milliseconds(30000)};

DuplicateEvidence in_phase(RunPhaseSeen phase, bool live) {
  DuplicateEvidence e;
  e.uav_id = 2;
  e.phase = phase;
  e.live_in_status = live;
  return e;
}

Kind at(const DuplicateEvidence& e, int ms, const DuplicateDeadlines& d = kDeadlines) {
  return judge_duplicate(e, d, t0 + milliseconds(ms)).kind;
}

TEST(DuplicateCheck, AFreeIdJoinsAfterTheCheckPeriod) {
  for (RunPhaseSeen phase : {RunPhaseSeen::kGathering, RunPhaseSeen::kRunning}) {
    const DuplicateEvidence e = in_phase(phase, false);
    EXPECT_EQ(at(e, 999), Kind::kWait);
    EXPECT_EQ(at(e, 1000), Kind::kJoin);
  }
}

// The CI failure this unit exists for: on a loaded host the duplicate had matched neither the
// live agent's AgentStatus nor the sim's TickInfo after 1 s, took "nothing heard" for "no
// run yet", joined, and flew beside the live agent. Without a RunStatus it now waits.
TEST(DuplicateCheck, NoRunStatusYetKeepsWaitingUntilTheJoinTimeout) {
  const DuplicateEvidence e = in_phase(RunPhaseSeen::kNone, false);
  EXPECT_EQ(at(e, 1000), Kind::kWait);
  EXPECT_EQ(at(e, 29999), Kind::kWait);
  // A sim that never says: the tick protocol reports it, not the duplicate check.
  EXPECT_EQ(at(e, 30000), Kind::kJoin);
}

TEST(DuplicateCheck, AnIdTheSimCountsLiveIsRefused) {
  for (RunPhaseSeen phase : {RunPhaseSeen::kGathering, RunPhaseSeen::kRunning}) {
    const auto v = judge_duplicate(in_phase(phase, true), kDeadlines, t0 + milliseconds(1000));
    EXPECT_EQ(v.kind, Kind::kRefuse);
    EXPECT_NE(v.why.find("live agent for uav 2"), std::string::npos) << v.why;
  }
}

TEST(DuplicateCheck, ARestartedAgentWaitsUntilItsDeadPredecessorIsDropped) {
  // Lease 1 s: the sim drops a dead agent by 1.6 s + 0.2 s margin after this one started.
  const DuplicateDeadlines d{t0 + milliseconds(1000), t0 + milliseconds(1800),
                             t0 + milliseconds(30000)};
  DuplicateEvidence e = in_phase(RunPhaseSeen::kRunning, true);  // still counted live
  EXPECT_EQ(at(e, 1000, d), Kind::kWait);
  EXPECT_EQ(at(e, 1799, d), Kind::kWait);
  e.live_in_status = false;  // the sim declared it lost: rejoin
  EXPECT_EQ(at(e, 1500, d), Kind::kJoin);
  e.live_in_status = true;  // never dropped: someone flies it
  EXPECT_EQ(at(e, 1800, d), Kind::kRefuse);
}

TEST(DuplicateCheck, AFinishedRunIsNoReasonToRefuse) {
  EXPECT_EQ(at(in_phase(RunPhaseSeen::kFinished, true), 1000), Kind::kJoin);
}

}  // namespace
}  // namespace swarm::middleware
