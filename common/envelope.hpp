#pragma once
// The controller inside the vehicle limits and around obstacles (MODEL.md §11, §12):
//   governed_control — the feedback-linearizing law of §3 on a governed error
//       E = k1 sat_ρ(Γ − R) + (Γ' − R'), its u clamped into the feasible box of §11.1;
//   barrier_filter   — the braking barrier of §12.3: keeps a control whose next state can
//       still stop short of every obstacle's clearance, else brakes.
// Both are pure functions of one vehicle's state, used by every path (common/guidance).

#include <Eigen/Core>
#include <span>

#include "common/controller.hpp"
#include "common/footprint_output.hpp"
#include "common/obstacles.hpp"
#include "common/vehicle_limits.hpp"
#include "common/vehicle_state.hpp"

namespace swarm {

/// Governor radii of MODEL.md §11.2 [m]: ρ_xy = η v_max (k1 + k2)/(k1 k2) and
/// ρ_z = η vz_max (k1 + k2)/(k1 k2); infinite when the bound is.
struct GovernorRadii {
  double xy = VehicleLimits::kInf;
  double z = VehicleLimits::kInf;
};
GovernorRadii governor_radii(const VehicleLimits& l, double k1, double k2);

/// e = Γ − R with its horizontal part clipped to norm ρ.xy and its vertical part to ±ρ.z.
Eigen::Vector3d governed_error(const Eigen::Vector3d& e, const GovernorRadii& rho);

/// As compute_control (same statuses, never throws, never NaN), with the governed error in
/// place of Γ − R, then u clamped into feasible_inputs(x, limits, p, dt).
ControlResult governed_control(const StateVector& x, const Reference& ref,
                               const Eigen::Vector3d& Fr, const SensorGeometry& g,
                               const VehicleParams& p, const ControllerGains& gains,
                               double rz_min, const VehicleLimits& limits,
                               const GovernorRadii& rho, double dt);

/// Braking distance of state x (MODEL.md §12.3): D(x) = braking_distance(v, u1_max/m) +
/// braking_distance(vz, u3_max) [m].
double stopping_distance(const StateVector& x, const VehicleLimits& l, const VehicleParams& p,
                         double dt);

/// The braking control at x: u1 = −sign(v) min(u1_max, m|v|/dt), u3 = −sign(vz)
/// min(u3_max, |vz|/dt), u2 kept from `u`.
InputVector braking_control(const StateVector& x, const InputVector& u, const VehicleLimits& l,
                            const VehicleParams& p, double dt);

/// The control to apply at x over [t, t + dt] given the wanted (feasible) u: u itself if
/// the state it leads to keeps h_o >= D for every obstacle at t + dt (`next`) and the step's
/// path fits into every h_o at t (`now`, widened by the obstacle's own motion over dt);
/// else braking_control(x, u). Requires finite u1_max and u3_max and v_min <= 0 (the
/// loader checks). Never throws.
InputVector barrier_filter(const StateVector& x, const InputVector& u,
                           std::span<const ObstacleState> now, std::span<const ObstacleState> next,
                           const VehicleLimits& l, const VehicleParams& p, double dt,
                           double rz_min);

}  // namespace swarm
