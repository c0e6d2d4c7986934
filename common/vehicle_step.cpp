#include "common/vehicle_step.hpp"

#include "common/rk4.hpp"

namespace swarm {

VehicleStepResult step_vehicle(const StateVector& x, const InputVector& u, double dt,
                               const VehicleParams& params, double rz_min) {
  const StateVector next = rk4_step(x, u, dt, params);
  // Runaway dynamics (see kDivergenceLimit): keep the last sound state, fault the vehicle.
  if (!next.allFinite() || next.cwiseAbs().maxCoeff() > kDivergenceLimit)
    return {x, VehicleStatus::kFaultDiverged, u};
  if (!(next[kRz] > rz_min)) return {next, VehicleStatus::kFaultMinAltitude, u};
  return {next, VehicleStatus::kActive, u};
}

VehicleStepResult step_vehicle(const StateVector& x, const InputVector& u, double dt,
                               const VehicleParams& params, double rz_min,
                               const VehicleLimits& limits) {
  if (!limits.active) return step_vehicle(x, u, dt, params, rz_min);
  const InputVector applied = clamp_input(x, u, limits, params, dt);
  const StateVector raw = rk4_step(x, applied, dt, params);
  if (!raw.allFinite() || raw.cwiseAbs().maxCoeff() > kDivergenceLimit)
    return {x, VehicleStatus::kFaultDiverged, applied};
  const StateVector next = clamp_state(raw, limits);
  if (!(next[kRz] > rz_min)) return {next, VehicleStatus::kFaultMinAltitude, applied};
  return {next, VehicleStatus::kActive, applied};
}

}  // namespace swarm
