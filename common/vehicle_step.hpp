#pragma once
// One plant step of one active vehicle with the fault policy of docs/faults.md: the single
// home of that rule, used by the plant (sim/plant.hpp) and by an agent predicting its own
// next state (common/next_row.hpp), so that both get the same bits.

#include "common/vehicle_state.hpp"

namespace swarm {

struct VehicleStepResult {
  StateVector x = StateVector::Zero();         ///< state after the step (or the kept state)
  VehicleStatus status = VehicleStatus::kActive;
};

/// Advances an active vehicle's state x by dt with u held (rk4_step). If the new state has a
/// non-finite component or one beyond kDivergenceLimit in magnitude, returns {x (unchanged),
/// kFaultDiverged}; else if its altitude is not above rz_min, {new state, kFaultMinAltitude};
/// else {new state, kActive}. Never throws.
VehicleStepResult step_vehicle(const StateVector& x, const InputVector& u, double dt,
                               const VehicleParams& params, double rz_min);

}  // namespace swarm
