#pragma once
// One plant step of one active vehicle with the fault policy of docs/faults.md: the single
// home of that rule, used by the plant (sim/plant.hpp) and by an agent predicting its own
// next state (common/next_row.hpp), so that both get the same bits.

#include "common/vehicle_limits.hpp"
#include "common/vehicle_state.hpp"

namespace swarm {

struct VehicleStepResult {
  StateVector x = StateVector::Zero();         ///< state after the step (or the kept state)
  VehicleStatus status = VehicleStatus::kActive;
  InputVector u = InputVector::Zero();         ///< the input applied over the step
};

/// Advances an active vehicle's state x by dt with u held (rk4_step). If the new state has a
/// non-finite component or one beyond kDivergenceLimit in magnitude, returns {x (unchanged),
/// kFaultDiverged}; else if its altitude is not above rz_min, {new state, kFaultMinAltitude};
/// else {new state, kActive}. Never throws.
VehicleStepResult step_vehicle(const StateVector& x, const InputVector& u, double dt,
                               const VehicleParams& params, double rz_min);

/// As above, inside the vehicle limits of MODEL.md §11 (common/vehicle_limits.hpp): u is
/// first clamped into feasible_inputs(x) (the applied input, returned in .u), and the new
/// state's v, ω, vz into their bands (clamp_state) before the fault policy. With inactive
/// limits it is the step above, bit for bit.
VehicleStepResult step_vehicle(const StateVector& x, const InputVector& u, double dt,
                               const VehicleParams& params, double rz_min,
                               const VehicleLimits& limits);

}  // namespace swarm
