// Γ' and Γ'' = A + B u against central finite differences of the dynamics at random states.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "common/footprint_output.hpp"
#include "common/vehicle_model.hpp"

namespace swarm {
namespace {

struct RandomCase {
  StateVector x;
  InputVector u;
  VehicleParams p;
  SensorGeometry g;
};

RandomCase random_case(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-100, 100), ang(-3.1, 3.1), spd(-15, 15), rate(-1, 1),
      alt(2, 60), mass(0.5, 3), phi(10, 89), uin(-5, 5);
  RandomCase c;
  c.x << pos(rng), pos(rng), ang(rng), spd(rng), rate(rng), alt(rng), rate(rng) * 3;
  c.u << uin(rng), uin(rng), uin(rng);
  c.p = VehicleParams{mass(rng), mass(rng)};
  c.g = SensorGeometry::from_phi_deg(phi(rng));
  return c;
}

TEST(FootprintOutput, CIsCotangentOfPhi) {
  EXPECT_NEAR(SensorGeometry::from_phi_deg(45).c, 1.0, 1e-15);
  EXPECT_NEAR(SensorGeometry::from_phi_deg(85).c, 1.0 / std::tan(85.0 * M_PI / 180.0), 1e-15);
  EXPECT_THROW(SensorGeometry::from_phi_deg(0), std::invalid_argument);
  EXPECT_THROW(SensorGeometry::from_phi_deg(90), std::invalid_argument);
}

TEST(FootprintOutput, FootprintLiesLAheadAlongHeading) {
  StateVector x;
  x << 3, 4, M_PI / 2, 10, 0, 20, 0;
  const auto g = SensorGeometry::from_phi_deg(45);  // c = 1, L = 20
  const Eigen::Vector3d gamma = footprint_output(x, g);
  EXPECT_NEAR(gamma.x(), 3.0, 1e-12);
  EXPECT_NEAR(gamma.y(), 24.0, 1e-12);
  EXPECT_EQ(gamma.z(), 20.0);
}

TEST(FootprintOutput, RateMatchesFiniteDifferenceOfDynamics) {
  std::mt19937 rng(7);
  for (int n = 0; n < 200; ++n) {
    const RandomCase c = random_case(rng);
    const StateVector f = vehicle_dynamics(c.x, c.u, c.p);
    const double h = 1e-6;
    const Eigen::Vector3d fd =
        (footprint_output(c.x + h * f, c.g) - footprint_output(c.x - h * f, c.g)) / (2 * h);
    const Eigen::Vector3d rate = footprint_output_rate(c.x, c.g);
    EXPECT_LT((fd - rate).norm(), 1e-6 * (1 + rate.norm())) << "case " << n;
  }
}

TEST(FootprintOutput, SecondDerivativeIsAPlusBu) {
  std::mt19937 rng(11);
  for (int n = 0; n < 200; ++n) {
    const RandomCase c = random_case(rng);
    const StateVector f = vehicle_dynamics(c.x, c.u, c.p);
    const double h = 1e-6;
    const Eigen::Vector3d fd =
        (footprint_output_rate(c.x + h * f, c.g) - footprint_output_rate(c.x - h * f, c.g)) /
        (2 * h);
    const Eigen::Vector3d ab =
        output_drift(c.x, c.g) + output_input_matrix(c.x, c.g, c.p) * c.u;
    EXPECT_LT((fd - ab).norm(), 1e-6 * (1 + ab.norm())) << "case " << n;
  }
}

TEST(FootprintOutput, DeterminantAndClosedFormSolve) {
  std::mt19937 rng(3);
  for (int n = 0; n < 100; ++n) {
    const RandomCase c = random_case(rng);
    const Eigen::Matrix3d B = output_input_matrix(c.x, c.g, c.p);
    const double L = c.g.c * c.x[kRz];
    EXPECT_NEAR(B.determinant(), L / (c.p.m * c.p.J), 1e-9 * std::abs(L / (c.p.m * c.p.J)));
    const Eigen::Vector3d w(1.5, -2.0, 0.7);
    const InputVector u = solve_output_input_matrix(c.x, c.g, c.p, w);
    EXPECT_LT((B * u - w).norm(), 1e-10 * (1 + u.norm()));
  }
}

TEST(FootprintOutput, BIsSingularAtGroundLevel) {
  StateVector x;
  x << 0, 0, 0.3, 5, 0.1, 0.0, 0;
  const auto g = SensorGeometry::from_phi_deg(60);
  EXPECT_EQ(output_input_matrix(x, g, VehicleParams{}).determinant(), 0.0);
}

}  // namespace
}  // namespace swarm
