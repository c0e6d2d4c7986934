#pragma once
// Vehicle-side failsafe for lost controls (MODEL.md §8): what the plant applies to a vehicle
// when no fresh control reached it for a tick. Pure functions and a small per-vehicle watch;
// no I/O. With a fresh control every tick nothing here changes the control (bit for bit).

#include <cstdint>
#include <optional>

#include "common/scenario.hpp"
#include "common/vehicle_state.hpp"

namespace swarm {

/// Parameters of the safe law (scenario keys params.failsafe_*; defaults and reasons in
/// MODEL.md §8). All must be finite; timeout_s > 0, gains >= 0 (the loader checks).
struct FailsafeParams {
  double timeout_s = 0.5;  ///< [s] T_fs: time without a fresh control before the safe law
  double k_v = 0.5;        ///< [1/s] planar speed damping
  double k_omega = 2.0;    ///< [1/s] yaw rate damping
  double k_z = 1.0;        ///< [1/s^2] altitude stiffness
  double d_z = 2.0;        ///< [1/s] climb rate damping

  static FailsafeParams from_scenario(const ScenarioParams& params);
  /// N_fs = max(1, round(timeout_s / dt)): the number of consecutive ticks without a fresh
  /// control after which the vehicle is in failsafe. dt > 0.
  std::int64_t timeout_ticks(double dt) const;
};

/// The altitude hold: u3 = -k_z (rz - z_hold) - d_z vz  [m/s^2].
double failsafe_vertical(const StateVector& x, double z_hold, const FailsafeParams& p);

/// The full safe law: u1 = -m k_v v, u2 = -J k_omega omega, u3 = failsafe_vertical().
InputVector failsafe_control(const StateVector& x, double z_hold, const FailsafeParams& p,
                             const VehicleParams& vehicle);

enum class FailsafeTransition { kNone, kEntered, kLeft };

/// Per-vehicle bookkeeping of the plant: ticks since the last fresh control, whether the
/// safe law is active, and the last fresh control.
struct ControlWatch {
  std::int64_t missed = 0;  ///< consecutive ticks without a fresh control
  bool failsafe = false;
  InputVector last = InputVector::Zero();  ///< last fresh control (zero before the first)

  /// The control to hold over this step. `fresh` set: returns it unchanged (a copy), resets
  /// missed, leaves failsafe (kLeft if it was active). `fresh` empty: missed += 1; while
  /// missed < timeout_ticks, u1 and u2 of the last fresh control are held and u3 is the
  /// altitude hold (a stale vertical command is never held); from missed == timeout_ticks on,
  /// the full safe law (kEntered on that tick).
  InputVector resolve(const std::optional<InputVector>& fresh, const StateVector& x,
                      double z_hold, const FailsafeParams& p, const VehicleParams& vehicle,
                      std::int64_t timeout_ticks, FailsafeTransition* transition = nullptr);
};

}  // namespace swarm
