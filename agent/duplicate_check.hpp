#pragma once
// Is another agent already flying this UAV? The joining agent's verdict — pure logic, no DDS.
//
// A second agent with a live agent's uav id must refuse to run (exit 3); an agent restarted
// after a crash must wait until the sim has dropped its dead predecessor, then rejoin.
// The evidence is the sim's RunStatus (TRANSIENT_LOCAL, written whenever it changes; from the
// pinned sim only), once discovery has matched its writer (measured: seconds on a loaded
// 2-core host): the phase of the run and the UAVs whose agent the sim counts as live, with
// their participants. Another participant's READY decides nothing (a stranger's READY must
// not make the real agent exit: docs/trust.md). The sim writes one before anything else, so
// every joiner eventually holds one: until it does, it knows nothing and waits (absence of
// evidence is not evidence — a duplicate on a loaded CI host once matched no writer within a
// fixed 1 s wait and flew beside the first).
// An id the sim still counts as live is taken only once the sim would have dropped a dead
// agent (lease + its 0.6-lease confirmation after this agent started, + delivery margin).
//
// Inputs: the evidence gathered so far and the clock. Output: wait, join or refuse.

#include <chrono>
#include <string>

namespace swarm::middleware {

enum class RunPhaseSeen { kNone, kGathering, kRunning, kFinished };

struct DuplicateEvidence {
  int uav_id = 0;
  RunPhaseSeen phase = RunPhaseSeen::kNone;  ///< the sim's latest RunStatus (kNone: none yet)
  bool live_in_status = false;               ///< uav_id is among its live UAVs, owned by another
                                             ///< participant
};

struct DuplicateDeadlines {
  using Clock = std::chrono::steady_clock;
  Clock::time_point check_until;      ///< look this long at least
  Clock::time_point dead_dropped_by;  ///< a dead predecessor is out of RunStatus by then
  Clock::time_point join_until;       ///< stop waiting for a RunStatus (the tick protocol
                                      ///< then reports the unreachable sim)
};

struct DuplicateVerdict {
  enum class Kind { kWait, kJoin, kRefuse };
  Kind kind = Kind::kWait;
  std::string why;  ///< what decided it (for the log)
};

/// The verdict at `now`. Never throws.
DuplicateVerdict judge_duplicate(const DuplicateEvidence& e, const DuplicateDeadlines& d,
                                 DuplicateDeadlines::Clock::time_point now);

}  // namespace swarm::middleware
