#include "common/envelope.hpp"

#include <algorithm>
#include <cmath>

#include "common/vehicle_step.hpp"

namespace swarm {

GovernorRadii governor_radii(const VehicleLimits& l, double k1, double k2) {
  const double scale = l.governor * (k1 + k2) / (k1 * k2);
  GovernorRadii r;
  if (std::isfinite(l.v_max)) r.xy = scale * l.v_max;
  if (std::isfinite(l.vz_max)) r.z = scale * l.vz_max;
  return r;
}

Eigen::Vector3d governed_error(const Eigen::Vector3d& e, const GovernorRadii& rho) {
  Eigen::Vector3d out = e;
  const double n = e.head<2>().norm();
  if (n > rho.xy) out.head<2>() *= rho.xy / n;
  out.z() = std::clamp(e.z(), -rho.z, rho.z);
  return out;
}

ControlResult governed_control(const StateVector& x, const Reference& ref,
                               const Eigen::Vector3d& Fr, const SensorGeometry& g,
                               const VehicleParams& p, const ControllerGains& gains,
                               double rz_min, const VehicleLimits& limits,
                               const GovernorRadii& rho, double dt) {
  ControlResult out;
  if (!x.allFinite() || !ref.R.allFinite() || !ref.Rd.allFinite() || !ref.Rdd.allFinite() ||
      !Fr.allFinite()) {
    out.status = ControlStatus::kNonFinite;
    return out;
  }
  if (!(x[kRz] > rz_min) || !(g.c * x[kRz] > 0.0)) {
    out.status = ControlStatus::kBelowAltitudeFloor;
    return out;
  }
  const Eigen::Vector3d gamma_rate_error = footprint_output_rate(x, g) - ref.Rd;
  out.E = gains.k1 * governed_error(footprint_output(x, g) - ref.R, rho) + gamma_rate_error;
  const Eigen::Vector3d chi = gains.k1 * gamma_rate_error - ref.Rdd;
  const Eigen::Vector3d v = -chi + gains.K * out.E + Fr;
  const InputVector u = solve_output_input_matrix(x, g, p, v - output_drift(x, g));
  if (!u.allFinite()) {
    out.status = ControlStatus::kNonFinite;
    return out;
  }
  out.u = clamp_input(x, u, limits, p, dt);
  return out;
}

double stopping_distance(const StateVector& x, const VehicleLimits& l, const VehicleParams& p,
                         double dt) {
  return braking_distance(x[kV], l.u1_max / p.m, dt) + braking_distance(x[kVz], l.u3_max, dt);
}

InputVector braking_control(const StateVector& x, const InputVector& u, const VehicleLimits& l,
                            const VehicleParams& p, double dt) {
  const auto brake = [dt](double s, double bound, double gain) {
    const double mag = std::min(bound, std::abs(s) / (gain * dt));
    return s > 0.0 ? -mag : (s < 0.0 ? mag : 0.0);
  };
  return {brake(x[kV], l.u1_max, 1.0 / p.m), u[1], brake(x[kVz], l.u3_max, 1.0)};
}

InputVector barrier_filter(const StateVector& x, const InputVector& u,
                           std::span<const ObstacleState> now, std::span<const ObstacleState> next,
                           const VehicleLimits& l, const VehicleParams& p, double dt,
                           double rz_min) {
  const VehicleStepResult step = step_vehicle(x, u, dt, p, rz_min, l);
  if (step.status != VehicleStatus::kActive) return u;  // the plant faults it either way
  const Eigen::Vector3d p0 = body_position(x), p1 = body_position(step.x);
  const double stop = stopping_distance(step.x, l, p, dt);
  // Path length of the step: |Δp| <= dt (max |v| + max |vz|) over the step (v linear in t).
  const double path = dt * (std::max(std::abs(x[kV]), std::abs(step.x[kV])) +
                            std::max(std::abs(x[kVz]), std::abs(step.x[kVz])));
  bool safe = true;
  for (std::size_t i = 0; i < next.size() && safe; ++i) {
    const double drift = dt * now[i].velocity.norm();
    safe = clearance_margin(next[i], p1) >= stop && clearance_margin(now[i], p0) >= path + drift;
  }
  if (safe) return u;
  return clamp_input(x, braking_control(x, u, l, p, dt), l, p, dt);
}

}  // namespace swarm
