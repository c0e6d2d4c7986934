#include "sim/failsafe.hpp"

#include <algorithm>
#include <cmath>

namespace swarm {

FailsafeParams FailsafeParams::from_scenario(const ScenarioParams& params) {
  FailsafeParams p;
  p.timeout_s = params.failsafe_timeout;
  p.k_v = params.failsafe_kv;
  p.k_omega = params.failsafe_komega;
  p.k_z = params.failsafe_kz;
  p.d_z = params.failsafe_dz;
  return p;
}

std::int64_t FailsafeParams::timeout_ticks(double dt) const {
  return std::max<std::int64_t>(1, std::llround(timeout_s / dt));
}

double failsafe_vertical(const StateVector& x, double z_hold, const FailsafeParams& p) {
  return -p.k_z * (x[kRz] - z_hold) - p.d_z * x[kVz];
}

InputVector failsafe_control(const StateVector& x, double z_hold, const FailsafeParams& p,
                             const VehicleParams& vehicle) {
  return {-vehicle.m * p.k_v * x[kV], -vehicle.J * p.k_omega * x[kOmega],
          failsafe_vertical(x, z_hold, p)};
}

InputVector ControlWatch::resolve(const std::optional<InputVector>& fresh, const StateVector& x,
                                  double z_hold, const FailsafeParams& p,
                                  const VehicleParams& vehicle, std::int64_t timeout_ticks,
                                  FailsafeTransition* transition) {
  FailsafeTransition t = FailsafeTransition::kNone;
  InputVector u;
  if (fresh) {
    if (failsafe) t = FailsafeTransition::kLeft;
    failsafe = false;
    missed = 0;
    last = *fresh;
    u = *fresh;
  } else {
    ++missed;
    if (missed >= timeout_ticks) {
      if (!failsafe) t = FailsafeTransition::kEntered;
      failsafe = true;
      u = failsafe_control(x, z_hold, p, vehicle);
    } else {
      u = {last[0], last[1], failsafe_vertical(x, z_hold, p)};
    }
  }
  if (transition != nullptr) *transition = t;
  return u;
}

}  // namespace swarm
