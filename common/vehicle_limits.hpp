#pragma once
// Vehicle limits of MODEL.md §11: the speed band, turn and climb rates and the input bounds,
// and the two maps that keep a vehicle inside them: the feasible input box of one held step
// and the state envelope the plant enforces. Without limits (VehicleLimits::active false)
// nothing here is used and every run is bit-identical to one without a `limits` group.
// Limits are resolved per UAV: a UAV's own `limits:` overrides params.limits key by key.

#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "common/scenario.hpp"
#include "common/vehicle_state.hpp"

namespace swarm {

struct VehicleLimits {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double v_min = -kInf, v_max = kInf;  ///< [m/s] planar speed band, v_min <= v_max
  double omega_max = kInf;             ///< [rad/s] |ω| bound
  double vz_max = kInf;                ///< [m/s] |vz| bound
  double u1_max = kInf;                ///< [N] |u1| bound
  double u2_max = kInf;                ///< [N m] |u2| bound
  double u3_max = kInf;                ///< [m/s^2] |u3| bound
  double governor = 0.8;               ///< η of the error governor (MODEL.md §11.2), (0, 1]
  bool active = false;                 ///< some limit is given

  /// The `params.limits.*` values of a scenario (unset = unbounded; governor 0.8).
  static VehicleLimits from_params(const ScenarioParams& p);
  /// UAV u's resolved limits: from_params(p) with every key u.limits sets replaced by its
  /// value; active when either gives a limit. Without u.limits: from_params(p), bit for bit.
  static VehicleLimits for_uav(const ScenarioParams& p, const UavSpec& u);

  bool operator==(const VehicleLimits&) const = default;
};

/// The keys of a `limits:` mapping (params.limits and a UAV's own) in the parameter table's
/// order, each with its UavLimitSpec member.
struct LimitKey {
  std::string_view key;                             ///< "v_min", ... ("limits." + key: table row)
  std::optional<double> UavLimitSpec::* member = nullptr;
};
std::span<const LimitKey> limit_keys();

/// Resolved limits of the scenario's UAV `uav_id` (for_uav of its UavSpec); an id that is
/// not in scenario.uavs (sorted by id) gets from_params.
VehicleLimits limits_of(const Scenario& scenario, int uav_id);

/// Every UAV's resolved limits, index-aligned with scenario.uavs.
std::vector<VehicleLimits> uav_limits(const Scenario& scenario);

/// Component-wise lower and upper bounds of u.
struct InputBox {
  InputVector lo = InputVector::Constant(-VehicleLimits::kInf);
  InputVector hi = InputVector::Constant(VehicleLimits::kInf);
};

/// The inputs that keep state x inside the limits over one step of dt with u held
/// (MODEL.md §11.1): u_i within ±u_i_max and v + dt u1/m in [v_min, v_max],
/// ω + dt u2/J in ±ω_max, vz + dt u3 in ±vz_max. Where the two intervals of a component do
/// not meet (a state outside its band), both bounds are the input bound nearest the band.
InputBox feasible_inputs(const StateVector& x, const VehicleLimits& l, const VehicleParams& p,
                         double dt);

/// u clamped component-wise into feasible_inputs(x, ...). Idempotent: clamping a clamped u
/// at the same x gives the same bits. A NaN component stays NaN (the step then faults).
InputVector clamp_input(const StateVector& x, const InputVector& u, const VehicleLimits& l,
                        const VehicleParams& p, double dt);

/// x with v, ω and vz clamped into their bands (the vehicle's envelope); positions, heading
/// and altitude unchanged.
StateVector clamp_state(const StateVector& x, const VehicleLimits& l);

/// True when v, ω and vz lie inside their bands.
bool within_limits(const StateVector& x, const VehicleLimits& l);

/// Braking distance bound of MODEL.md §11.3 for speed s [m/s] and deceleration a [m/s^2]:
/// s²/(2a) + |s| dt/2 (infinite if a is not > 0 and s != 0).
double braking_distance(double s, double a, double dt);

}  // namespace swarm
