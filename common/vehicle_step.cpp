#include "common/vehicle_step.hpp"

#include "common/rk4.hpp"

namespace swarm {

VehicleStepResult step_vehicle(const StateVector& x, const InputVector& u, double dt,
                               const VehicleParams& params, double rz_min) {
  const StateVector next = rk4_step(x, u, dt, params);
  // Runaway dynamics (see kDivergenceLimit): keep the last sound state, fault the vehicle.
  if (!next.allFinite() || next.cwiseAbs().maxCoeff() > kDivergenceLimit)
    return {x, VehicleStatus::kFaultDiverged};
  if (!(next[kRz] > rz_min)) return {next, VehicleStatus::kFaultMinAltitude};
  return {next, VehicleStatus::kActive};
}

}  // namespace swarm
