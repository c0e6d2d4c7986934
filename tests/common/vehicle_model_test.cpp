#include <gtest/gtest.h>

#include <cmath>

#include "common/rk4.hpp"
#include "common/vehicle_model.hpp"

namespace swarm {
namespace {

TEST(VehicleModel, DynamicsFollowModelEquations) {
  StateVector x;
  x << 1, 2, 0.5, 10, 0.2, 20, -1;
  const InputVector u(2, 3, -0.5);
  const VehicleParams p{2.0, 4.0};
  const StateVector dx = vehicle_dynamics(x, u, p);
  EXPECT_DOUBLE_EQ(dx[kRx], 10 * std::cos(0.5));
  EXPECT_DOUBLE_EQ(dx[kRy], 10 * std::sin(0.5));
  EXPECT_DOUBLE_EQ(dx[kTheta], 0.2);
  EXPECT_DOUBLE_EQ(dx[kV], 1.0);
  EXPECT_DOUBLE_EQ(dx[kOmega], 0.75);
  EXPECT_DOUBLE_EQ(dx[kRz], -1);
  EXPECT_DOUBLE_EQ(dx[kVz], -0.5);
}

TEST(Rk4, StraightLineAndConstantAccelerationAreExact) {
  StateVector x;
  x << 0, 0, 0, 10, 0, 20, 0;
  const InputVector u(0, 0, 2.0);  // vz' = 2
  StateVector y = x;
  for (int k = 0; k < 100; ++k) y = rk4_step(y, u, 0.01, VehicleParams{});
  EXPECT_NEAR(y[kRx], 10.0, 1e-12);
  EXPECT_NEAR(y[kRz], 20.0 + 0.5 * 2.0 * 1.0, 1e-12);
  EXPECT_NEAR(y[kVz], 2.0, 1e-12);
}

TEST(Rk4, CircleIsFourthOrderAccurate) {
  // Constant speed and yaw rate: a circle of radius v/ω. Halving dt cuts the error ~16x.
  auto error = [](double dt) {
    StateVector x;
    x << 0, 0, 0, 10, 0.5, 20, 0;
    const int n = static_cast<int>(std::lround(2.0 / dt));
    for (int k = 0; k < n; ++k) x = rk4_step(x, InputVector::Zero(), dt, VehicleParams{});
    const double r = 10 / 0.5, th = 0.5 * 2.0;
    return std::hypot(x[kRx] - r * std::sin(th), x[kRy] - r * (1 - std::cos(th)));
  };
  const double e1 = error(0.1), e2 = error(0.05);
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
}

}  // namespace
}  // namespace swarm
