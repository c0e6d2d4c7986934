#include "sim/control_check.hpp"

namespace swarm {

ControlVerdict check_control(const ControlFacts& f) {
  if (!f.known_id) return ControlVerdict::kUnknownId;
  if (!f.finite) return ControlVerdict::kNonfinite;
  if (f.assigned_target < -1 || f.assigned_target >= f.num_targets) return ControlVerdict::kMalformed;
  if (f.tick > f.current_tick || (f.tick == f.current_tick && f.round > f.current_round)) {
    return ControlVerdict::kFuture;
  }
  if (f.tick < f.current_tick || f.round < f.current_round) return ControlVerdict::kLate;
  return f.from_owner ? ControlVerdict::kApply : ControlVerdict::kNotOwner;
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
