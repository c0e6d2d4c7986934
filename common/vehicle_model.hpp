#pragma once
// Continuous-time vehicle dynamics x' = f(x, u) of MODEL.md §1.

#include "common/vehicle_state.hpp"

namespace swarm {

/// Returns x' = f(x, u): rx' = v cos θ, ry' = v sin θ, θ' = ω, v' = u1/m, ω' = u2/J,
/// rz' = vz, vz' = u3. Pure; never throws.
StateVector vehicle_dynamics(const StateVector& x, const InputVector& u, const VehicleParams& p);

}  // namespace swarm
