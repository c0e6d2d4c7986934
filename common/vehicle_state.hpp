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
};

inline const char* to_string(VehicleStatus s) {
  switch (s) {
    case VehicleStatus::kActive: return "active";
    case VehicleStatus::kFaultMinAltitude: return "fault_min_altitude";
    case VehicleStatus::kLost: return "lost";
  }
  return "unknown";
}

}  // namespace swarm
