// Target motions: exact R' and R'' (against finite differences), the centroid and D.
#include <gtest/gtest.h>

#include "common/target_motion.hpp"

namespace swarm {
namespace {

TargetSpec circle_target() {
  TargetSpec t;
  t.id = 2;
  t.x = 10;
  t.y = -5;
  t.motion.type = TargetMotionSpec::Type::kCircle;
  t.motion.radius = 30;
  t.motion.omega = 0.3;
  t.motion.phase_deg = 45;
  return t;
}

TEST(TargetMotion, CircleDerivativesMatchFiniteDifferences) {
  const TargetSpec t = circle_target();
  const double h = 1e-5;
  for (double time : {0.0, 1.3, 7.7, 40.0}) {
    const auto k = target_kinematics(t, time);
    const auto kp = target_kinematics(t, time + h), km = target_kinematics(t, time - h);
    EXPECT_LT(((kp.pos - km.pos) / (2 * h) - k.vel).norm(), 1e-6);
    EXPECT_LT(((kp.vel - km.vel) / (2 * h) - k.acc).norm(), 1e-6);
    EXPECT_NEAR((k.pos - Eigen::Vector2d(10, -5)).norm(), 30.0, 1e-12);
  }
  const auto k0 = target_kinematics(t, 0);
  EXPECT_NEAR(k0.pos.x(), 10 + 30 * std::cos(M_PI / 4), 1e-12);
}

TEST(TargetMotion, ConstantVelocityAndStatic) {
  TargetSpec t;
  t.x = 1;
  t.y = 2;
  t.motion.type = TargetMotionSpec::Type::kConstantVelocity;
  t.motion.vx = 1.5;
  t.motion.vy = -0.5;
  const auto k = target_kinematics(t, 4.0);
  EXPECT_DOUBLE_EQ(k.pos.x(), 7.0);
  EXPECT_DOUBLE_EQ(k.pos.y(), 0.0);
  EXPECT_EQ(k.vel, Eigen::Vector2d(1.5, -0.5));
  EXPECT_EQ(k.acc, Eigen::Vector2d::Zero());
  t.motion.type = TargetMotionSpec::Type::kStatic;
  EXPECT_EQ(target_kinematics(t, 4.0).pos, Eigen::Vector2d(1, 2));
}

TEST(TargetMotion, CentroidMovesWithTargetsAndCentresD) {
  Scenario s;
  s.params.D_l = 120;
  s.params.D_w = 60;
  TargetSpec a;
  a.id = 1;
  a.x = 40;
  a.motion.type = TargetMotionSpec::Type::kConstantVelocity;
  a.motion.vx = 2;
  s.targets = {a, circle_target()};
  const TargetField f = evaluate_targets(s, 3.0);
  const auto ka = target_kinematics(s.targets[0], 3.0), kb = target_kinematics(s.targets[1], 3.0);
  EXPECT_LT((f.centroid.pos - (ka.pos + kb.pos) / 2).norm(), 1e-12);
  EXPECT_LT((f.centroid.vel - (ka.vel + kb.vel) / 2).norm(), 1e-12);
  EXPECT_LT((f.centroid.acc - (ka.acc + kb.acc) / 2).norm(), 1e-12);
  EXPECT_EQ(f.area.cx, f.centroid.pos.x());
  EXPECT_TRUE(f.area.contains(f.centroid.pos.x() + 60, f.centroid.pos.y() - 30));  // closed
  EXPECT_FALSE(f.area.contains(f.centroid.pos.x() + 60.001, f.centroid.pos.y()));
  const Reference r = reference_for(f, kCentroid, 25);
  EXPECT_EQ(r.R.z(), 25);
  EXPECT_EQ(r.Rd.z(), 0);
  EXPECT_EQ(r.R.head<2>(), f.centroid.pos);
  EXPECT_EQ(reference_for(f, 0, 20).Rd.head<2>(), ka.vel);
}

}  // namespace
}  // namespace swarm
