#pragma once
// Classic fourth-order Runge-Kutta step of the vehicle dynamics with the input held constant
// over the step (zero-order hold, MODEL.md §6).

#include "common/vehicle_state.hpp"

namespace swarm {

/// Advances x by dt under x' = f(x, u) with u constant over [t, t + dt]. Never throws.
StateVector rk4_step(const StateVector& x, const InputVector& u, double dt,
                     const VehicleParams& p);

}  // namespace swarm
