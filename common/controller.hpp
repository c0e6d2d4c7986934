#pragma once
// MIMO feedback-linearizing controller of MODEL.md §3 (paper eqs. 5-9):
//   E = k1 (Γ - R) + (Γ' - R'),   χ = k1 (Γ' - R') - R'',
//   v = -χ + K E + Fr,            u = B(x)^-1 (-A(x) + v),
// so that the closed loop is E' = K E + Fr.

#include <Eigen/Core>

#include "common/footprint_output.hpp"
#include "common/vehicle_state.hpp"

namespace swarm {

/// Reference R(t) = [γx, γy, γz] and its first two time derivatives.
struct Reference {
  Eigen::Vector3d R = Eigen::Vector3d::Zero();    ///< [m]
  Eigen::Vector3d Rd = Eigen::Vector3d::Zero();   ///< [m/s]
  Eigen::Vector3d Rdd = Eigen::Vector3d::Zero();  ///< [m/s^2]
};

struct ControllerGains {
  double k1 = 1.0;                                  ///< [1/s] > 0
  Eigen::Matrix3d K = -Eigen::Matrix3d::Identity();  ///< Hurwitz
};

enum class ControlStatus {
  kOk,
  kBelowAltitudeFloor,  ///< rz <= rz_min: B is (near) singular, no control is computed
  kNonFinite,           ///< the state or the reference was not finite
};

struct ControlResult {
  InputVector u = InputVector::Zero();          ///< zero unless status == kOk
  ControlStatus status = ControlStatus::kOk;
  Eigen::Vector3d E = Eigen::Vector3d::Zero();  ///< tracking error E (MODEL.md §3)
};

/// Tracking error E = k1 (Γ - R) + (Γ' - R').
Eigen::Vector3d tracking_error(const StateVector& x, const Reference& ref,
                               const SensorGeometry& g, double k1);

/// Computes u = B^-1 (-A + v). Inputs: the vehicle state x, its reference, the repulsion
/// term Fr [m/s^2], the geometry, vehicle parameters, gains and the altitude floor rz_min.
/// Outputs a finite u with status kOk, or u = 0 with status kBelowAltitudeFloor when
/// x.rz <= rz_min, or kNonFinite when an input or the result is not finite. Never throws
/// and never returns NaN or Inf.
ControlResult compute_control(const StateVector& x, const Reference& ref,
                              const Eigen::Vector3d& Fr, const SensorGeometry& g,
                              const VehicleParams& p, const ControllerGains& gains,
                              double rz_min);

}  // namespace swarm
