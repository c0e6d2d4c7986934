#pragma once
// Is another agent already flying this UAV? The joining agent's verdict — pure logic, no DDS.
//
// A second agent with a live agent's uav id must refuse to run (exit 3), and a restarted
// agent whose predecessor died must wait until the sim has dropped that one, then rejoin.
// Two pieces of evidence reach a joining agent, each only once discovery has matched it
// with the right writer (measured: up to 2.3 s on a loaded 2-core host, sometimes more):
//   (a) the other agent's AgentStatus READY for this id (TRANSIENT_LOCAL: it arrives as
//       soon as the two participants have matched);
//   (b) the sim's TickInfo roster: the id is still in the roster of a tick that arrived
//       after the sim would have dropped a dead agent (lease + its 0.6-lease confirmation).
// Absence of evidence is not evidence: before a TickInfo has arrived, the agent cannot
// tell "no run yet" from "not matched yet" — unless the sim says so. It does: ScenarioInfo
// is re-published with started = true just before tick 0, so a joiner that holds
// started = false knows the sim is still gathering its agents (then only (a) can tell),
// and one that holds started = true waits for a TickInfo (up to the join timeout).
//
// Inputs: the evidence gathered so far and the clock. Output: wait, join or refuse.

#include <chrono>
#include <cstdint>
#include <string>

namespace swarm::middleware {

struct DuplicateEvidence {
  using Clock = std::chrono::steady_clock;
  int uav_id = 0;
  bool ready_seen = false;          ///< another participant's READY AgentStatus for this id
  bool run_started = false;         ///< the run's ScenarioInfo said started = true
  bool run_finished = false;        ///< a TickInfo with finished = true arrived
  std::int64_t roster_tick = -1;    ///< tick of the newest TickInfo (-1: none yet)
  bool in_roster = false;           ///< uav_id is in that TickInfo's roster
  Clock::time_point roster_at{};    ///< when that TickInfo arrived
};

struct DuplicateDeadlines {
  using Clock = std::chrono::steady_clock;
  Clock::time_point check_until;      ///< look for (a) at least this long
  Clock::time_point dead_dropped_by;  ///< a dead predecessor is out of the roster by then
  Clock::time_point join_until;       ///< give up waiting for evidence (the sim is stuck or
                                      ///< unreachable: the tick protocol will tell)
};

struct DuplicateVerdict {
  enum class Kind { kWait, kJoin, kRefuse };
  Kind kind = Kind::kWait;
  std::string why;  ///< kRefuse: what showed that the id is live; kJoin: why joining is safe
};

/// The verdict at `now`. Never throws.
DuplicateVerdict judge_duplicate(const DuplicateEvidence& e, const DuplicateDeadlines& d,
                                 DuplicateEvidence::Clock::time_point now);

}  // namespace swarm::middleware
