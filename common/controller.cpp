#include "common/controller.hpp"

namespace swarm {

Eigen::Vector3d tracking_error(const StateVector& x, const Reference& ref,
                               const SensorGeometry& g, double k1) {
  return k1 * (footprint_output(x, g) - ref.R) + (footprint_output_rate(x, g) - ref.Rd);
}

ControlResult compute_control(const StateVector& x, const Reference& ref,
                              const Eigen::Vector3d& Fr, const SensorGeometry& g,
                              const VehicleParams& p, const ControllerGains& gains,
                              double rz_min) {
  ControlResult out;
  if (!x.allFinite() || !ref.R.allFinite() || !ref.Rd.allFinite() || !ref.Rdd.allFinite() ||
      !Fr.allFinite()) {
    out.status = ControlStatus::kNonFinite;
    return out;
  }
  // det B = L/(m J) with L = c rz: below the floor B is singular or nearly so.
  if (!(x[kRz] > rz_min) || !(g.c * x[kRz] > 0.0)) {
    out.status = ControlStatus::kBelowAltitudeFloor;
    return out;
  }
  const Eigen::Vector3d gamma_rate_error = footprint_output_rate(x, g) - ref.Rd;
  out.E = gains.k1 * (footprint_output(x, g) - ref.R) + gamma_rate_error;
  const Eigen::Vector3d chi = gains.k1 * gamma_rate_error - ref.Rdd;
  const Eigen::Vector3d v = -chi + gains.K * out.E + Fr;
  const InputVector u = solve_output_input_matrix(x, g, p, v - output_drift(x, g));
  if (!u.allFinite()) {
    out.status = ControlStatus::kNonFinite;
    return out;
  }
  out.u = u;
  return out;
}

}  // namespace swarm
