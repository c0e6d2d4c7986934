#pragma once
// Sensor footprint and altitude output of MODEL.md §2 (paper eq. 14), its first derivative,
// and the decomposition Γ'' = A(x) + B(x) u used by the feedback linearization.
//
// The sensor looks forward and down at the fixed angle φ; the footprint lies L = c·rz ahead
// of the body with c = cot φ (MODEL.md's fix of the paper's "c = tan φ").

#include <Eigen/Core>

#include "common/vehicle_state.hpp"

namespace swarm {

/// Sensor geometry: c = cot φ for 0 < φ < π/2.
struct SensorGeometry {
  double c = 0.0;  ///< [-] cot φ; L = c·rz is the horizontal look-ahead [m]
  /// Builds the geometry from φ in degrees. Throws std::invalid_argument unless 0 < φ < 90.
  static SensorGeometry from_phi_deg(double phi_deg);
};

/// Γ = [rx + L cos θ, ry + L sin θ, rz] [m].
Eigen::Vector3d footprint_output(const StateVector& x, const SensorGeometry& g);

/// Γ' [m/s].
Eigen::Vector3d footprint_output_rate(const StateVector& x, const SensorGeometry& g);

/// Drift term A(x) of Γ'' = A + B u [m/s^2].
Eigen::Vector3d output_drift(const StateVector& x, const SensorGeometry& g);

/// Input matrix B(x) of Γ'' = A + B u; det B = L/(m J), singular at rz = 0.
Eigen::Matrix3d output_input_matrix(const StateVector& x, const SensorGeometry& g,
                                    const VehicleParams& p);

/// Solves B(x) u = w in closed form (B's upper-left 2x2 block is a scaled rotation).
/// Precondition: L = c·rz != 0 (callers check the altitude floor first); with L = 0 the
/// result is not finite.
InputVector solve_output_input_matrix(const StateVector& x, const SensorGeometry& g,
                                      const VehicleParams& p, const Eigen::Vector3d& w);

}  // namespace swarm
