#include "common/vehicle_limits.hpp"

#include <algorithm>
#include <cmath>

namespace swarm {
namespace {

// [lo, hi] of one input: |u| <= b and s + dt g u within [s_lo, s_hi].
void component_box(double s, double s_lo, double s_hi, double g, double b, double dt, double& lo,
                   double& hi) {
  const double rate_lo = (s_lo - s) / (g * dt);
  const double rate_hi = (s_hi - s) / (g * dt);
  lo = std::max(-b, rate_lo);
  hi = std::min(b, rate_hi);
  if (lo > hi) {
    // The state is outside its band (or rounding): push toward the band as hard as allowed.
    const double toward = rate_hi < -b ? -b : b;
    lo = hi = toward;
  }
}

double clamp_value(double u, double lo, double hi) { return u < lo ? lo : (u > hi ? hi : u); }

}  // namespace

VehicleLimits VehicleLimits::from_params(const ScenarioParams& p) {
  VehicleLimits l;
  const auto take = [&l](const std::optional<double>& value, double& into) {
    if (!value) return;
    into = *value;
    l.active = true;
  };
  take(p.limit_v_min, l.v_min);
  take(p.limit_v_max, l.v_max);
  take(p.limit_omega_max, l.omega_max);
  take(p.limit_vz_max, l.vz_max);
  take(p.limit_u1_max, l.u1_max);
  take(p.limit_u2_max, l.u2_max);
  take(p.limit_u3_max, l.u3_max);
  if (p.limit_governor) l.governor = *p.limit_governor;
  return l;
}

std::span<const LimitKey> limit_keys() {
  static constexpr LimitKey kKeys[] = {
      {"v_min", &UavLimitSpec::v_min},         {"v_max", &UavLimitSpec::v_max},
      {"omega_max", &UavLimitSpec::omega_max}, {"vz_max", &UavLimitSpec::vz_max},
      {"u1_max", &UavLimitSpec::u1_max},       {"u2_max", &UavLimitSpec::u2_max},
      {"u3_max", &UavLimitSpec::u3_max},       {"governor", &UavLimitSpec::governor}};
  return kKeys;
}

VehicleLimits VehicleLimits::for_uav(const ScenarioParams& p, const UavSpec& u) {
  VehicleLimits l = from_params(p);
  const UavLimitSpec& own = u.limits;
  if (!own.any()) return l;
  const auto take = [&l](const std::optional<double>& value, double& into) {
    if (!value) return;
    into = *value;
    l.active = true;
  };
  take(own.v_min, l.v_min);
  take(own.v_max, l.v_max);
  take(own.omega_max, l.omega_max);
  take(own.vz_max, l.vz_max);
  take(own.u1_max, l.u1_max);
  take(own.u2_max, l.u2_max);
  take(own.u3_max, l.u3_max);
  if (own.governor) l.governor = *own.governor;
  return l;
}

VehicleLimits limits_of(const Scenario& scenario, int uav_id) {
  const auto it = std::lower_bound(scenario.uavs.begin(), scenario.uavs.end(), uav_id,
                                   [](const UavSpec& u, int id) { return u.id < id; });
  if (it == scenario.uavs.end() || it->id != uav_id) return VehicleLimits::from_params(scenario.params);
  return VehicleLimits::for_uav(scenario.params, *it);
}

std::vector<VehicleLimits> uav_limits(const Scenario& scenario) {
  std::vector<VehicleLimits> out;
  out.reserve(scenario.uavs.size());
  for (const UavSpec& u : scenario.uavs) out.push_back(VehicleLimits::for_uav(scenario.params, u));
  return out;
}

InputBox feasible_inputs(const StateVector& x, const VehicleLimits& l, const VehicleParams& p,
                         double dt) {
  InputBox box;
  component_box(x[kV], l.v_min, l.v_max, 1.0 / p.m, l.u1_max, dt, box.lo[0], box.hi[0]);
  component_box(x[kOmega], -l.omega_max, l.omega_max, 1.0 / p.J, l.u2_max, dt, box.lo[1],
                box.hi[1]);
  component_box(x[kVz], -l.vz_max, l.vz_max, 1.0, l.u3_max, dt, box.lo[2], box.hi[2]);
  return box;
}

InputVector clamp_input(const StateVector& x, const InputVector& u, const VehicleLimits& l,
                        const VehicleParams& p, double dt) {
  const InputBox box = feasible_inputs(x, l, p, dt);
  return {clamp_value(u[0], box.lo[0], box.hi[0]), clamp_value(u[1], box.lo[1], box.hi[1]),
          clamp_value(u[2], box.lo[2], box.hi[2])};
}

StateVector clamp_state(const StateVector& x, const VehicleLimits& l) {
  StateVector out = x;
  out[kV] = clamp_value(x[kV], l.v_min, l.v_max);
  out[kOmega] = clamp_value(x[kOmega], -l.omega_max, l.omega_max);
  out[kVz] = clamp_value(x[kVz], -l.vz_max, l.vz_max);
  return out;
}

bool within_limits(const StateVector& x, const VehicleLimits& l) {
  return x[kV] >= l.v_min && x[kV] <= l.v_max && std::abs(x[kOmega]) <= l.omega_max &&
         std::abs(x[kVz]) <= l.vz_max;
}

double braking_distance(double s, double a, double dt) {
  if (s == 0.0) return 0.0;
  if (!(a > 0.0)) return VehicleLimits::kInf;
  return s * s / (2.0 * a) + std::abs(s) * dt / 2.0;
}

}  // namespace swarm
