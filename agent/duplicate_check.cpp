#include "agent/duplicate_check.hpp"

namespace swarm::middleware {

DuplicateVerdict judge_duplicate(const DuplicateEvidence& e, const DuplicateDeadlines& d,
                                 DuplicateEvidence::Clock::time_point now) {
  using Kind = DuplicateVerdict::Kind;
  if (e.ready_seen) return {Kind::kRefuse, "its AgentStatus is READY"};
  if (now < d.check_until) return {Kind::kWait, {}};
  if (e.run_finished) return {Kind::kJoin, "the run is over"};
  if (e.roster_tick < 0) {
    // No TickInfo yet. Gathering agents: only (a) could tell, and it has had its time.
    if (!e.run_started) return {Kind::kJoin, "the sim has not started the run"};
    if (now >= d.join_until) return {Kind::kJoin, "no tick arrived before the join timeout"};
    return {Kind::kWait, {}};  // under way: a TickInfo will say who flies
  }
  if (!e.in_roster) return {Kind::kJoin, "not in the sim's roster"};
  if (e.roster_at >= d.dead_dropped_by) {
    return {Kind::kRefuse, "uav " + std::to_string(e.uav_id) + " is still in the sim's roster of tick " +
                               std::to_string(e.roster_tick)};
  }
  if (now >= d.join_until) return {Kind::kJoin, "the sim kept a dead agent past the join timeout"};
  return {Kind::kWait, {}};  // in the roster: a predecessor that died is not dropped yet
}

}  // namespace swarm::middleware
