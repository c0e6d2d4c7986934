// The vehicle limits and the obstacle barrier of MODEL.md §11-§12 (common/vehicle_limits,
// common/envelope, common/obstacles): property tests over random states and inputs, the
// governor's convergence on far targets, the barrier's guarantee, the geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/envelope.hpp"
#include "common/obstacles.hpp"
#include "common/target_motion.hpp"
#include "common/vehicle_limits.hpp"
#include "common/vehicle_step.hpp"

namespace swarm {
namespace {

VehicleLimits test_limits() {
  VehicleLimits l;
  l.v_min = 0.0;
  l.v_max = 25.0;
  l.omega_max = 1.0;
  l.vz_max = 5.0;
  l.u1_max = 8.0;
  l.u2_max = 2.0;
  l.u3_max = 5.0;
  l.active = true;
  return l;
}

constexpr double kDt = 0.01;
const VehicleParams kVehicle{1.3, 0.7};

StateVector random_state(std::mt19937_64& rng, const VehicleLimits& l) {
  std::uniform_real_distribution<double> pos(-500.0, 500.0), angle(-M_PI, M_PI), unit(0.0, 1.0);
  StateVector x;
  x << pos(rng), pos(rng), angle(rng), l.v_min + (l.v_max - l.v_min) * unit(rng),
      l.omega_max * (2.0 * unit(rng) - 1.0), 5.0 + 40.0 * unit(rng),
      l.vz_max * (2.0 * unit(rng) - 1.0);
  // Every tenth state sits exactly on a band's edge.
  if (unit(rng) < 0.1) x[kV] = unit(rng) < 0.5 ? l.v_min : l.v_max;
  if (unit(rng) < 0.1) x[kOmega] = unit(rng) < 0.5 ? -l.omega_max : l.omega_max;
  return x;
}

TEST(VehicleLimits, EveryClampedInputAndNextStateStaysInside) {
  const VehicleLimits l = test_limits();
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> big(-1e4, 1e4);
  for (int trial = 0; trial < 20000; ++trial) {
    const StateVector x = random_state(rng, l);
    const InputVector u(big(rng), big(rng), big(rng));
    const InputVector c = clamp_input(x, u, l, kVehicle, kDt);
    ASSERT_LE(std::abs(c[0]), l.u1_max);
    ASSERT_LE(std::abs(c[1]), l.u2_max);
    ASSERT_LE(std::abs(c[2]), l.u3_max);
    EXPECT_EQ(clamp_input(x, c, l, kVehicle, kDt), c) << "idempotent";
    const VehicleStepResult next = step_vehicle(x, u, kDt, kVehicle, 1.0, l);
    EXPECT_EQ(next.u, c);
    ASSERT_TRUE(within_limits(next.x, l)) << next.x.transpose();
    // The clamp of the state only removes rounding: RK4 of the clamped input lands within
    // 1e-12 of the band.
    const StateVector raw = step_vehicle(x, c, kDt, kVehicle, 1.0).x;
    EXPECT_NEAR(raw[kV], next.x[kV], 1e-12);
    EXPECT_NEAR(raw[kOmega], next.x[kOmega], 1e-12);
    EXPECT_NEAR(raw[kVz], next.x[kVz], 1e-12);
  }
}

TEST(VehicleLimits, InactiveLimitsAreTheUnlimitedStepBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-50.0, 50.0);
  for (int trial = 0; trial < 1000; ++trial) {
    StateVector x;
    x << d(rng), d(rng), d(rng), d(rng), d(rng), 30.0 + d(rng), d(rng);
    const InputVector u(d(rng), d(rng), d(rng));
    const VehicleStepResult a = step_vehicle(x, u, kDt, kVehicle, 1.0);
    const VehicleStepResult b = step_vehicle(x, u, kDt, kVehicle, 1.0, VehicleLimits{});
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(b.u, u);
  }
}

TEST(VehicleLimits, StateOutsideItsBandIsPushedBackAsHardAsAllowed) {
  const VehicleLimits l = test_limits();
  StateVector x = StateVector::Zero();
  x[kRz] = 20.0;
  x[kV] = 40.0;  // above v_max
  const InputBox box = feasible_inputs(x, l, kVehicle, kDt);
  EXPECT_EQ(box.lo[0], -l.u1_max);
  EXPECT_EQ(box.hi[0], -l.u1_max);
}

TEST(Governor, ErrorIsClippedToTheRadiiAndUntouchedInside) {
  const GovernorRadii rho = governor_radii(test_limits(), 1.0, 1.0);
  EXPECT_DOUBLE_EQ(rho.xy, 0.8 * 25.0 * 2.0);
  EXPECT_DOUBLE_EQ(rho.z, 0.8 * 5.0 * 2.0);
  const Eigen::Vector3d inside(3.0, -4.0, 1.0);
  EXPECT_EQ(governed_error(inside, rho), inside);
  const Eigen::Vector3d far = governed_error({3000.0, -4000.0, -100.0}, rho);
  EXPECT_NEAR(far.head<2>().norm(), rho.xy, 1e-12);
  EXPECT_NEAR(far.x() / far.y(), -0.75, 1e-12);
  EXPECT_EQ(far.z(), -rho.z);
  EXPECT_EQ(governor_radii(VehicleLimits{}, 1.0, 1.0).xy, VehicleLimits::kInf);
}

TEST(Governor, NearTheReferenceItIsTheLawOfSection3BitForBit) {
  const SensorGeometry g = SensorGeometry::from_phi_deg(85.0);
  const ControllerGains gains{1.0, -Eigen::Matrix3d::Identity()};
  VehicleLimits wide;  // bounds far beyond what the law asks here
  wide.v_min = -1e3;
  wide.v_max = 1e3;
  wide.omega_max = 1e3;
  wide.vz_max = 1e3;
  wide.active = true;
  const GovernorRadii rho = governor_radii(wide, 1.0, 1.0);
  StateVector x;
  x << 1.0, -2.0, 0.3, 4.0, 0.1, 20.0, 0.5;
  Reference ref;
  ref.R = {5.0, 3.0, 20.0};
  const Eigen::Vector3d Fr(0.2, -0.1, 0.0);
  const ControlResult a = compute_control(x, ref, Fr, g, kVehicle, gains, 1.0);
  const ControlResult b = governed_control(x, ref, Fr, g, kVehicle, gains, 1.0, wide, rho, kDt);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.E, b.E);
}

// One vehicle under the governed law and the limited plant: does it reach a target
// `distance` away in direction `bearing` from heading 0, every tick inside the limits?
double time_to_converge(double distance, double bearing, double t_max) {
  const VehicleLimits l = test_limits();
  const SensorGeometry g = SensorGeometry::from_phi_deg(85.0);
  const ControllerGains gains{1.0, -Eigen::Matrix3d::Identity()};
  const VehicleParams p{1.0, 1.0};
  const GovernorRadii rho = governor_radii(l, 1.0, 1.0);
  StateVector x;
  x << 0.0, 0.0, 0.0, 10.0, 0.0, 20.0, 0.0;
  Reference ref;
  ref.R = {distance * std::cos(bearing), distance * std::sin(bearing), 20.0};
  for (int k = 0; k * kDt < t_max; ++k) {
    if ((footprint_output(x, g) - ref.R).head<2>().norm() < 1.0 && x[kV] < 0.5) return k * kDt;
    const ControlResult c = governed_control(x, ref, Eigen::Vector3d::Zero(), g, p, gains, 1.0, l,
                                             rho, kDt);
    EXPECT_EQ(c.status, ControlStatus::kOk);
    EXPECT_LE(std::abs(c.u[0]), l.u1_max);
    EXPECT_LE(std::abs(c.u[1]), l.u2_max);
    EXPECT_LE(std::abs(c.u[2]), l.u3_max);
    const VehicleStepResult next = step_vehicle(x, c.u, kDt, p, 1.0, l);
    EXPECT_EQ(next.status, VehicleStatus::kActive);
    EXPECT_TRUE(within_limits(next.x, l));
    x = next.x;
  }
  return -1.0;
}

TEST(Governor, FarTargetsInEveryDirectionConvergeInsideTheLimits) {
  for (const double distance : {1000.0, 3000.0}) {
    for (int i = 0; i < 8; ++i) {
      const double bearing = 0.1 + i * M_PI / 4.0;  // 0.1: not exactly behind (§11.2)
      const double t = time_to_converge(distance, bearing, 400.0);
      EXPECT_GT(t, distance / 25.0) << distance << " m, bearing " << bearing;
      EXPECT_LT(t, distance / 20.0 + 60.0) << distance << " m, bearing " << bearing;
    }
  }
}

// ---- obstacles ----

ObstacleState cylinder(double x, double y, double r, double h, double clearance) {
  ObstacleState o;
  o.centre = {x, y, 0.0};
  o.radius = r;
  o.height = h;
  o.clearance = clearance;
  return o;
}

TEST(ObstacleGeometry, NearestPointsOfCylinderAndSphere) {
  const ObstacleState c = cylinder(0.0, 0.0, 10.0, 30.0, 2.0);
  SurfacePoint s = nearest_surface_point(c, {20.0, 0.0, 10.0});
  EXPECT_DOUBLE_EQ(s.distance, 10.0);
  EXPECT_EQ(s.q, Eigen::Vector3d(10.0, 0.0, 10.0));
  s = nearest_surface_point(c, {3.0, 4.0, 40.0});  // above the top
  EXPECT_DOUBLE_EQ(s.distance, 10.0);
  s = nearest_surface_point(c, {16.0, 0.0, 38.0});  // off the rim
  EXPECT_DOUBLE_EQ(s.distance, 10.0);
  s = nearest_surface_point(c, {7.0, 0.0, 10.0});  // inside, nearer the mantle
  EXPECT_DOUBLE_EQ(s.distance, -3.0);
  EXPECT_DOUBLE_EQ(clearance_margin(c, {20.0, 0.0, 10.0}), 8.0);
  ObstacleState sphere;
  sphere.shape = ObstacleSpec::Shape::kSphere;
  sphere.centre = {0.0, 0.0, 20.0};
  sphere.radius = 5.0;
  s = nearest_surface_point(sphere, {0.0, 3.0, 24.0});
  EXPECT_DOUBLE_EQ(s.distance, 0.0);
  EXPECT_NEAR((s.q - Eigen::Vector3d(0.0, 3.0, 24.0)).norm(), 0.0, 1e-12);
}

TEST(ObstacleRepulsion, PaperFormAwayFromTheNearestPointAndCut) {
  const std::vector<ObstacleState> obs = {cylinder(0.0, 0.0, 10.0, 30.0, 2.0)};
  const ObstacleRepulsionParams p{2.0, 5.0};
  const Eigen::Vector3d f = obstacle_repulsion({14.0, 0.0, 10.0}, obs, p);
  EXPECT_NEAR(f.x(), 2.0 * std::exp(-16.0 / 50.0) * 4.0, 1e-12);
  EXPECT_EQ(f.y(), 0.0);
  EXPECT_EQ(f.z(), 0.0);
  EXPECT_EQ(obstacle_repulsion({10.0 + 45.0, 0.0, 10.0}, obs, p), Eigen::Vector3d::Zero());
}

TEST(ObstacleMotion, MovesAsATarget) {
  ObstacleSpec s;
  s.x = 1.0;
  s.y = 2.0;
  s.radius = 3.0;
  s.height = 4.0;
  s.motion.type = TargetMotionSpec::Type::kConstantVelocity;
  s.motion.vx = 2.0;
  const std::vector<ObstacleSpec> specs{s};
  const auto at = evaluate_obstacles(specs, 5.0);
  EXPECT_EQ(at[0].centre, Eigen::Vector3d(11.0, 2.0, 0.0));
  EXPECT_EQ(at[0].velocity, Eigen::Vector2d(2.0, 0.0));
}

// The barrier's guarantee (MODEL.md §12.3): from any state of S, whatever control is wanted
// — here the worst: full thrust and descent straight at the obstacle — no body ever enters
// the clearance.
TEST(Barrier, NoBodyEntersTheClearanceWhateverIsWanted) {
  const VehicleLimits l = test_limits();
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int braked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<ObstacleState> obs = {cylinder(0.0, 0.0, 5.0 + 10.0 * unit(rng), 10.0 + 40.0 * unit(rng),
                                               3.0 * unit(rng))};
    ObstacleState sphere;
    sphere.shape = ObstacleSpec::Shape::kSphere;
    sphere.centre = {60.0 * unit(rng) - 30.0, 60.0 * unit(rng) - 30.0, 10.0 + 30.0 * unit(rng)};
    sphere.radius = 2.0 + 5.0 * unit(rng);
    sphere.clearance = 2.0;
    sphere.id = 1;
    obs.push_back(sphere);
    StateVector x;
    do {
      x = random_state(rng, l);
      x.head<2>() *= 0.2;
    } while (![&] {
      for (const auto& o : obs)
        if (clearance_margin(o, body_position(x)) < stopping_distance(x, l, kVehicle, kDt)) return false;
      return true;
    }());
    const double aim = unit(rng) < 0.5 ? 0.0 : sphere.centre.z();
    for (int k = 0; k < 1500; ++k) {
      // Wanted: turn toward the obstacle's axis, full thrust, dive or climb toward `aim`.
      const double bearing = std::atan2(-x[kRy], -x[kRx]);
      const double turn = std::remainder(bearing - x[kTheta], 2.0 * M_PI);
      const InputVector wanted = clamp_input(
          x, InputVector(l.u1_max, 50.0 * turn - 10.0 * x[kOmega], aim < x[kRz] ? -5.0 : 5.0), l,
          kVehicle, kDt);
      const InputVector u = barrier_filter(x, wanted, obs, obs, l, kVehicle, kDt, 1.0);
      if (u != wanted) ++braked;
      const VehicleStepResult next = step_vehicle(x, u, kDt, kVehicle, 1.0, l);
      if (next.status != VehicleStatus::kActive) break;
      x = next.x;
      for (const auto& o : obs) {
        ASSERT_GE(clearance_margin(o, body_position(x)), 0.0) << "trial " << trial << " k " << k;
      }
    }
  }
  EXPECT_GT(braked, 0);  // the adversary was stopped, not absent
}

TEST(Barrier, BrakingControlIsFeasibleAndStops) {
  const VehicleLimits l = test_limits();
  StateVector x;
  x << 0.0, 0.0, 0.0, 20.0, 0.5, 20.0, -4.0;
  const InputVector b = braking_control(x, InputVector(1.0, 0.3, 2.0), l, kVehicle, kDt);
  EXPECT_EQ(b, clamp_input(x, b, l, kVehicle, kDt));
  EXPECT_EQ(b[1], 0.3);
  const double d0 = stopping_distance(x, l, kVehicle, kDt);
  Eigen::Vector3d start = body_position(x);
  double travelled = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const StateVector next =
        step_vehicle(x, braking_control(x, InputVector::Zero(), l, kVehicle, kDt), kDt, kVehicle, 1.0, l).x;
    travelled += (body_position(next) - body_position(x)).norm();
    x = next;
  }
  EXPECT_EQ(x[kV], 0.0);
  EXPECT_EQ(x[kVz], 0.0);
  EXPECT_LE(travelled, d0);
  EXPECT_LE((body_position(x) - start).norm(), d0);
}

}  // namespace
}  // namespace swarm
