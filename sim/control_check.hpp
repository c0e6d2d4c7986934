#pragma once
// The sim's verdict on one received Control sample — pure logic, no DDS.
//
// The rule (docs/faults.md "Bad samples on the wire"): the content is checked first, then who
// sent it, so that every bad sample is counted as what it is, whoever sent it. In order:
// an unknown UAV id, a non-finite u, an assigned target outside [-1, num_targets) or a table
// assignment that is not well formed (table_assignment_well_formed), a tick or
// round not yet published (future), a tick or round already closed (late: ignored, counted in
// distributed.late_controls); only a sample for the open tick and round is then checked for
// its sender (not the UAV's agent: not_owner) and applied otherwise. Never throws.

#include <cstdint>
#include <set>

#include "allocator/assignment.hpp"

namespace swarm {

enum class ControlVerdict {
  kApply,      ///< for the open tick and round, from the UAV's agent
  kUnknownId,  ///< no such UAV in the scenario
  kNonfinite,  ///< u has a NaN or an infinity
  kMalformed,  ///< assigned target < -1 or >= num_targets, or a malformed table assignment
  kFuture,     ///< a tick (or a round of the open tick) not yet published
  kLate,       ///< a tick or round already closed (from any sender)
  kNotOwner,   ///< well-formed and current, but not from the UAV's agent
};

/// What on_control knows about a sample. (tick, round) is the sample's, (current_tick,
/// current_round) the open one's.
struct ControlFacts {
  bool known_id = false;
  bool finite = false;
  int assigned_target = -1;
  int num_targets = 0;
  bool table_well_formed = true;  ///< table_assignment_well_formed() of its table assignment
  std::int64_t tick = 0, round = 0;
  std::int64_t current_tick = 0, current_round = 0;
  bool from_owner = false;
};

/// A Control's table assignment (emulated links, MODEL.md §10.4): empty, or at most
/// `known_ids.size()` entries with strictly increasing ids, every id one of `known_ids`,
/// every target in [-1, num_targets), `uav_id` among them with `assigned_target`.
bool table_assignment_well_formed(const Assignment& a, int uav_id, int assigned_target,
                                  const std::set<int>& known_ids, int num_targets);

/// The verdict of the rule above.
ControlVerdict check_control(const ControlFacts& f);

/// "unknown_id", "nonfinite", "malformed", "future", "late", "not_owner" or "apply".
const char* to_string(ControlVerdict v);

}  // namespace swarm
