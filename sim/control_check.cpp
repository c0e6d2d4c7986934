#include "sim/control_check.hpp"

namespace swarm {

ControlVerdict check_control(const ControlFacts& f) {
  if (!f.known_id) return ControlVerdict::kUnknownId;
  if (!f.finite) return ControlVerdict::kNonfinite;
  if (f.assigned_target < -1 || f.assigned_target >= f.num_targets || !f.table_well_formed) {
    return ControlVerdict::kMalformed;
  }
  if (f.tick > f.current_tick || (f.tick == f.current_tick && f.round > f.current_round)) {
    return ControlVerdict::kFuture;
  }
  if (f.tick < f.current_tick || f.round < f.current_round) return ControlVerdict::kLate;
  return f.from_owner ? ControlVerdict::kApply : ControlVerdict::kNotOwner;
}

bool table_assignment_well_formed(const Assignment& a, int uav_id, int assigned_target,
                                  const std::set<int>& known_ids, int num_targets) {
  if (a.entries.empty()) return true;
  if (a.entries.size() > known_ids.size()) return false;
  bool own = false;
  for (std::size_t i = 0; i < a.entries.size(); ++i) {
    const Assignment::Entry& e = a.entries[i];
    if (i > 0 && e.uav_id <= a.entries[i - 1].uav_id) return false;
    if (known_ids.count(e.uav_id) == 0) return false;
    if (e.target_index < -1 || e.target_index >= num_targets) return false;
    if (e.uav_id == uav_id) own = e.target_index == assigned_target;
  }
  return own;
}

const char* to_string(ControlVerdict v) {
  switch (v) {
    case ControlVerdict::kApply: return "apply";
    case ControlVerdict::kUnknownId: return "unknown_id";
    case ControlVerdict::kNonfinite: return "nonfinite";
    case ControlVerdict::kMalformed: return "malformed";
    case ControlVerdict::kFuture: return "future";
    case ControlVerdict::kLate: return "late";
    case ControlVerdict::kNotOwner: return "not_owner";
  }
  return "?";
}

}  // namespace swarm
