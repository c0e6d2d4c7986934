#pragma once
// The 7-state UAV model of MODEL.md §1 (paper eq. 13): state and input vectors.
//
// State x = [rx, ry, theta, v, omega, rz, vz]
//   rx, ry  [m]     horizontal position, world frame (x east, y north, z up)
//   theta   [rad]   heading, counter-clockwise from +x
//   v       [m/s]   planar speed along the heading
//   omega   [rad/s] yaw rate
//   rz      [m]     altitude above the ground plane z = 0
//   vz      [m/s]   climb rate
// Input u = [u1, u2, u3]: u1 [N] thrust along the heading, u2 [N m] yaw torque,
//   u3 [m/s^2] = F3/m - g (vertical acceleration command).

#include <Eigen/Core>

namespace swarm {

using StateVector = Eigen::Matrix<double, 7, 1>;
using InputVector = Eigen::Vector3d;

/// Named indices into StateVector.
enum StateIndex : int { kRx = 0, kRy = 1, kTheta = 2, kV = 3, kOmega = 4, kRz = 5, kVz = 6 };

/// Mass-like parameters of one vehicle (MODEL.md §1). Both must be > 0.
struct VehicleParams {
  double m = 1.0;  ///< [kg] mass
  double J = 1.0;  ///< [kg m^2] yaw inertia
};

/// Body position p = [rx, ry, rz] used by the repulsion of MODEL.md §4.
inline Eigen::Vector3d body_position(const StateVector& x) { return {x[kRx], x[kRy], x[kRz]}; }

}  // namespace swarm

namespace swarm {

/// What became of a vehicle (also on the wire: idl VehicleStatus).
enum class VehicleStatus {
  kActive,            ///< controlled and integrated
  kFaultMinAltitude,  ///< reached rz <= rz_min: frozen where it faulted, out of the swarm
  kLost,              ///< (distributed) its agent vanished: frozen until an agent rejoins
  kFaultDiverged,     ///< its state left the sound numeric range (kDivergenceLimit): frozen
                      ///< at its last sound state, out of the swarm
};

/// [SI units] A vehicle whose next state has a component that is not finite or whose
/// magnitude exceeds this is faulted (kFaultDiverged) instead of integrated on. Why: the
/// paper's linear feedback with a large tracking error (a target 1 km away, k2 = 1) commands
/// ~1000 m/s^2, and under the zero-order hold at dt = 0.01 s the heading/speed dynamics can
/// then run away without bound (measured: |v| 1e43 m/s within 0.33 s, 1e166 by 0.35 s). Long
/// before anything overflows to Inf the numbers mean nothing; beyond 1e100 the squares in
/// distances and repulsion exponents would overflow (1e200 < DBL_MAX ~ 1.8e308), so at this
/// limit every derived quantity is still finite and no NaN reaches the outputs or the wire.
inline constexpr double kDivergenceLimit = 1e100;

inline const char* to_string(VehicleStatus s) {
  switch (s) {
    case VehicleStatus::kActive: return "active";
    case VehicleStatus::kFaultMinAltitude: return "fault_min_altitude";
    case VehicleStatus::kLost: return "lost";
    case VehicleStatus::kFaultDiverged: return "fault_diverged";
  }
  return "unknown";
}

}  // namespace swarm
