#include "common/footprint_output.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace swarm {

SensorGeometry SensorGeometry::from_phi_deg(double phi_deg) {
  if (!(phi_deg > 0.0 && phi_deg < 90.0)) {
    throw std::invalid_argument("phi_deg must lie in (0, 90), got " + std::to_string(phi_deg));
  }
  return SensorGeometry{1.0 / std::tan(phi_deg * std::numbers::pi / 180.0)};
}

Eigen::Vector3d footprint_output(const StateVector& x, const SensorGeometry& g) {
  const double L = g.c * x[kRz];
  return {x[kRx] + L * std::cos(x[kTheta]), x[kRy] + L * std::sin(x[kTheta]), x[kRz]};
}

Eigen::Vector3d footprint_output_rate(const StateVector& x, const SensorGeometry& g) {
  const double L = g.c * x[kRz];
  const double c = std::cos(x[kTheta]), s = std::sin(x[kTheta]);
  const double v = x[kV], w = x[kOmega], vz = x[kVz];
  return {v * c - L * w * s + g.c * vz * c, v * s + L * w * c + g.c * vz * s, vz};
}

Eigen::Vector3d output_drift(const StateVector& x, const SensorGeometry& g) {
  const double L = g.c * x[kRz];
  const double c = std::cos(x[kTheta]), s = std::sin(x[kTheta]);
  const double v = x[kV], w = x[kOmega], vz = x[kVz];
  return {-v * w * s - L * w * w * c - 2.0 * g.c * vz * w * s,
          v * w * c - L * w * w * s + 2.0 * g.c * vz * w * c, 0.0};
}

Eigen::Matrix3d output_input_matrix(const StateVector& x, const SensorGeometry& g,
                                    const VehicleParams& p) {
  const double L = g.c * x[kRz];
  const double c = std::cos(x[kTheta]), s = std::sin(x[kTheta]);
  Eigen::Matrix3d B;
  B << c / p.m, -L * s / p.J, g.c * c,  //
      s / p.m, L * c / p.J, g.c * s,    //
      0.0, 0.0, 1.0;
  return B;
}

InputVector solve_output_input_matrix(const StateVector& x, const SensorGeometry& g,
                                      const VehicleParams& p, const Eigen::Vector3d& w) {
  // Third row: u3 = w3. The first two rows then read
  //   [c/m  -L s/J; s/m  L c/J] [u1; u2] = [w1 - c_φ c u3; w2 - c_φ s u3] =: [a; b],
  // whose inverse is u1 = m (c a + s b), u2 = (J/L)(-s a + c b).
  const double L = g.c * x[kRz];
  const double c = std::cos(x[kTheta]), s = std::sin(x[kTheta]);
  const double u3 = w[2];
  const double a = w[0] - g.c * c * u3;
  const double b = w[1] - g.c * s * u3;
  return {p.m * (c * a + s * b), (p.J / L) * (-s * a + c * b), u3};
}

}  // namespace swarm
