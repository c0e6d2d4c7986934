// The feedback linearization of MODEL.md §3: exact cancellation, the zero-order-hold error
// order, the Lyapunov decrease, and the altitude-floor guard.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "common/controller.hpp"
#include "common/rk4.hpp"
#include "common/vehicle_model.hpp"

namespace swarm {
namespace {

const SensorGeometry kGeom = SensorGeometry::from_phi_deg(85);
const VehicleParams kVehicle{1.0, 1.0};

StateVector start_state() {
  StateVector x;
  x << -100, -100, 0.3, 10, 0, 25, 0;
  return x;
}

// A reference moving on a circle, so that R' and R'' are exercised too.
Reference circle_reference(double t) {
  const double r = 30, w = 0.2;
  Reference ref;
  ref.R = {r * std::cos(w * t), r * std::sin(w * t), 20};
  ref.Rd = {-r * w * std::sin(w * t), r * w * std::cos(w * t), 0};
  ref.Rdd = {-r * w * w * std::cos(w * t), -r * w * w * std::sin(w * t), 0};
  return ref;
}

InputVector control_at(const StateVector& x, double t, const ControllerGains& gains) {
  const ControlResult c =
      compute_control(x, circle_reference(t), Eigen::Vector3d::Zero(), kGeom, kVehicle, gains, 1.0);
  EXPECT_EQ(c.status, ControlStatus::kOk);
  return c.u;
}

Eigen::Vector3d error_at(const StateVector& x, double t, const ControllerGains& gains) {
  return tracking_error(x, circle_reference(t), kGeom, gains.k1);
}

// RK4 of the closed loop with the control re-evaluated at every stage (no hold).
StateVector closed_loop_step(const StateVector& x, double t, double h, const ControllerGains& g) {
  auto f = [&](const StateVector& s, double tau) {
    return vehicle_dynamics(s, control_at(s, tau, g), kVehicle);
  };
  const StateVector k1 = f(x, t);
  const StateVector k2 = f(x + 0.5 * h * k1, t + 0.5 * h);
  const StateVector k3 = f(x + 0.5 * h * k2, t + 0.5 * h);
  const StateVector k4 = f(x + h * k3, t + h);
  return x + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
}

void expect_exact_cancellation(const ControllerGains& gains) {
  StateVector x = start_state();
  const Eigen::Vector3d E0 = error_at(x, 0, gains);
  const double h = 1e-3, T = 3.0;
  const int n = static_cast<int>(std::lround(T / h));
  for (int k = 0; k < n; ++k) x = closed_loop_step(x, k * h, h, gains);
  const Eigen::Vector3d expected = (gains.K * T).exp() * E0;
  const Eigen::Vector3d actual = error_at(x, n * h, gains);
  EXPECT_LT((actual - expected).norm(), 1e-7 * E0.norm())
      << "actual " << actual.transpose() << " expected " << expected.transpose();
}

TEST(Controller, ExactCancellationWithDiagonalK) {
  expect_exact_cancellation(ControllerGains{1.0, -Eigen::Matrix3d::Identity()});
}

TEST(Controller, ExactCancellationWithGeneralHurwitzK) {
  Eigen::Matrix3d K;
  K << -1.5, 0.4, 0.0,  //
      -0.3, -0.8, 0.1,  //
      0.0, 0.2, -2.0;
  ASSERT_LT(K.eigenvalues().real().maxCoeff(), 0.0);
  expect_exact_cancellation(ControllerGains{0.7, K});
}

double held_control_error(double dt, const ControllerGains& gains) {
  StateVector x = start_state();
  const Eigen::Vector3d E0 = error_at(x, 0, gains);
  const double T = 2.0;
  const int n = static_cast<int>(std::lround(T / dt));
  for (int k = 0; k < n; ++k) x = rk4_step(x, control_at(x, k * dt, gains), dt, kVehicle);
  const Eigen::Vector3d expected = (gains.K * T).exp() * E0;
  return (error_at(x, n * dt, gains) - expected).norm() / E0.norm();
}

TEST(Controller, HeldControlErrorIsFirstOrderInDt) {
  const ControllerGains gains{1.0, -Eigen::Matrix3d::Identity()};
  const double e1 = held_control_error(0.01, gains);
  const double e2 = held_control_error(0.005, gains);
  EXPECT_LT(e1, 0.02);
  EXPECT_GT(e1, 1e-5);  // the hold does cost something: this is not the exact loop
  EXPECT_NEAR(e1 / e2, 2.0, 0.3);
}

TEST(Controller, LyapunovFunctionDecreasesWithoutRepulsion) {
  const double k2 = 1.0;
  const ControllerGains gains{1.0, -k2 * Eigen::Matrix3d::Identity()};
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() / (2 * k2);
  ASSERT_LT((gains.K.transpose() * P + P * gains.K + Eigen::Matrix3d::Identity()).norm(), 1e-15);
  StateVector x = start_state();
  const double dt = 0.01;
  double V = error_at(x, 0, gains).dot(P * error_at(x, 0, gains));
  const double V0 = V;
  int checked = 0;
  for (int k = 0; k < 2000 && V > 1e-10 * V0; ++k) {
    x = rk4_step(x, control_at(x, k * dt, gains), dt, kVehicle);
    const Eigen::Vector3d E = error_at(x, (k + 1) * dt, gains);
    const double V_next = E.dot(P * E);
    ASSERT_LT(V_next, V) << "tick " << k;
    V = V_next;
    ++checked;
  }
  EXPECT_GT(checked, 500);
  EXPECT_LT(V, 1e-3 * V0);
}

TEST(Controller, BelowAltitudeFloorGivesZeroControlNeverNaN) {
  StateVector x = start_state();
  const ControllerGains gains;
  for (double rz : {1.0, 0.5, 0.0, -3.0}) {
    x[kRz] = rz;
    const ControlResult c =
        compute_control(x, circle_reference(0), Eigen::Vector3d::Zero(), kGeom, kVehicle, gains, 1.0);
    EXPECT_EQ(c.status, ControlStatus::kBelowAltitudeFloor) << rz;
    EXPECT_TRUE(c.u.allFinite());
    EXPECT_EQ(c.u.norm(), 0.0);
  }
  // With a zero floor, an altitude just above the ground still gives a finite control.
  x[kRz] = 1e-9;
  const ControlResult c =
      compute_control(x, circle_reference(0), Eigen::Vector3d::Zero(), kGeom, kVehicle, gains, 0.0);
  EXPECT_TRUE(c.u.allFinite());
}

TEST(Controller, NonFiniteInputIsReportedNotPropagated) {
  StateVector x = start_state();
  x[kV] = std::nan("");
  const ControlResult c = compute_control(x, circle_reference(0), Eigen::Vector3d::Zero(), kGeom,
                                          kVehicle, ControllerGains{}, 1.0);
  EXPECT_EQ(c.status, ControlStatus::kNonFinite);
  EXPECT_TRUE(c.u.allFinite());
}

}  // namespace
}  // namespace swarm
