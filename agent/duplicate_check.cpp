#include "agent/duplicate_check.hpp"

namespace swarm::middleware {

DuplicateVerdict judge_duplicate(const DuplicateEvidence& e, const DuplicateDeadlines& d,
                                 DuplicateDeadlines::Clock::time_point now) {
  using Kind = DuplicateVerdict::Kind;
  if (now < d.check_until) return {Kind::kWait, {}};
  switch (e.phase) {
    case RunPhaseSeen::kNone:
      if (now >= d.join_until) return {Kind::kJoin, "no RunStatus arrived before the join timeout"};
      return {Kind::kWait, {}};
    case RunPhaseSeen::kFinished:
      return {Kind::kJoin, "the run is over"};
    case RunPhaseSeen::kGathering:
    case RunPhaseSeen::kRunning:
      break;
  }
  if (!e.live_in_status) return {Kind::kJoin, "the sim counts no live agent for it"};
  if (now >= d.dead_dropped_by) {
    return {Kind::kRefuse, "the sim still counts a live agent for uav " + std::to_string(e.uav_id)};
  }
  return {Kind::kWait, {}};  // maybe a predecessor that died and is not dropped yet
}

}  // namespace swarm::middleware
