// The failsafe law of MODEL.md §8: entry, exit, the equations, and no stale vertical command.
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "common/run_metrics.hpp"
#include "sim/failsafe.hpp"
#include "sim/plant.hpp"
#include "sim/swarm_guidance.hpp"

namespace swarm {
namespace {

StateVector state(double v, double omega, double rz, double vz) {
  StateVector x;
  x << 1.0, 2.0, 0.3, v, omega, rz, vz;
  return x;
}

TEST(Failsafe, LawIsTheStatedEquations) {
  const FailsafeParams p{0.5, 0.5, 2.0, 1.0, 2.0};
  const VehicleParams veh{3.0, 4.0};
  const StateVector x = state(10.0, 0.2, 15.0, -1.5);
  const InputVector u = failsafe_control(x, 20.0, p, veh);
  EXPECT_EQ(u[0], -3.0 * 0.5 * 10.0);
  EXPECT_EQ(u[1], -4.0 * 2.0 * 0.2);
  EXPECT_EQ(u[2], -1.0 * (15.0 - 20.0) - 2.0 * -1.5);
  EXPECT_EQ(failsafe_vertical(x, 20.0, p), u[2]);
}

TEST(Failsafe, TimeoutTicksRoundsAndIsAtLeastOne) {
  FailsafeParams p;
  EXPECT_EQ(p.timeout_ticks(0.01), 50);
  p.timeout_s = 0.004;
  EXPECT_EQ(p.timeout_ticks(0.01), 1);
  p.timeout_s = 0.126;
  EXPECT_EQ(p.timeout_ticks(0.01), 13);
}

TEST(Failsafe, FreshControlIsAppliedUnchanged) {
  ControlWatch w;
  const FailsafeParams p;
  const InputVector fresh(0.1234567, -7.5, 1e-300);
  FailsafeTransition t = FailsafeTransition::kEntered;
  const InputVector u = w.resolve(fresh, state(5, 0, 20, 0), 20.0, p, {}, 50, &t);
  EXPECT_EQ(u, fresh);
  EXPECT_EQ(t, FailsafeTransition::kNone);
  EXPECT_EQ(w.missed, 0);
  EXPECT_FALSE(w.failsafe);
}

TEST(Failsafe, StaleTicksHoldHorizontalButNeverTheVerticalCommand) {
  ControlWatch w;
  const FailsafeParams p;
  const StateVector x = state(5.0, 0.1, 20.0, -1.0);
  w.resolve(InputVector(1.0, 2.0, -5.0), x, 20.0, p, {}, 50);
  const InputVector u = w.resolve(std::nullopt, x, 20.0, p, {}, 50);
  EXPECT_EQ(u[0], 1.0);
  EXPECT_EQ(u[1], 2.0);
  EXPECT_EQ(u[2], failsafe_vertical(x, 20.0, p));  // +2: brakes the descent, not -5
  EXPECT_GT(u[2], 0.0);
  EXPECT_FALSE(w.failsafe);
}

TEST(Failsafe, EnteredAfterTimeoutTicksLeftOnFirstFreshControl) {
  ControlWatch w;
  const FailsafeParams p;
  const VehicleParams veh;
  const StateVector x = state(5.0, 0.1, 18.0, 0.5);
  FailsafeTransition t{};
  for (int n = 1; n < 50; ++n) {
    w.resolve(std::nullopt, x, 20.0, p, veh, 50, &t);
    ASSERT_EQ(t, FailsafeTransition::kNone) << n;
    ASSERT_FALSE(w.failsafe) << n;
  }
  InputVector u = w.resolve(std::nullopt, x, 20.0, p, veh, 50, &t);
  EXPECT_EQ(t, FailsafeTransition::kEntered);
  EXPECT_TRUE(w.failsafe);
  EXPECT_EQ(u, failsafe_control(x, 20.0, p, veh));
  w.resolve(std::nullopt, x, 20.0, p, veh, 50, &t);
  EXPECT_EQ(t, FailsafeTransition::kNone);
  u = w.resolve(InputVector(1, 1, 1), x, 20.0, p, veh, 50, &t);
  EXPECT_EQ(t, FailsafeTransition::kLeft);
  EXPECT_EQ(u, InputVector(1, 1, 1));
  EXPECT_FALSE(w.failsafe);
  EXPECT_EQ(w.missed, 0);
}

Scenario one_uav(double rz, double vz) {
  Scenario s;
  s.name = "failsafe";
  s.params.t_end = 10.0;
  UavSpec u;
  u.id = 1;
  u.z = rz;
  u.v = 8.0;
  u.omega = 0.4;
  u.vz = vz;
  u.altitude_cmd = 20.0;
  s.uavs.push_back(u);
  TargetSpec t;
  t.id = 1;
  s.targets.push_back(t);
  return s;
}

TEST(Failsafe, PlantWithEveryControlPresentEqualsPlainStepBitForBit) {
  const Scenario s = one_uav(20.0, 0.0);
  Plant a(s), b(s);
  for (int k = 0; k < 100; ++k) {
    const InputVector u(0.01 * k, -0.02 * k, 0.5 - 0.01 * k);
    const std::vector<InputVector> plain{u};
    const std::vector<std::optional<InputVector>> slots{u};
    a.step(plain);
    b.step(slots);
    ASSERT_EQ(a.vehicles()[0].x, b.vehicles()[0].x) << k;
  }
}

TEST(Failsafe, ControlForPreviewsWhatTheStepAppliesAndChangesNothing) {
  const Scenario s = one_uav(20.0, -1.0);
  Plant plant(s);
  const InputVector u(0.3, -0.1, 0.2);
  EXPECT_EQ(plant.control_for(0, u), u);
  plant.step(std::vector<std::optional<InputVector>>{u});
  for (int k = 0; k < 80; ++k) {  // stale ticks, then the safe law (N_fs = 50)
    const StateVector before = plant.vehicles()[0].x;
    const InputVector preview = plant.control_for(0, std::nullopt);
    EXPECT_EQ(plant.control_for(0, std::nullopt), preview) << k;  // no state changed
    EXPECT_EQ(plant.vehicles()[0].x, before) << k;
    plant.step(std::vector<std::optional<InputVector>>{std::nullopt});
    EXPECT_EQ(plant.vehicles()[0].applied_u, preview) << k;
  }
  EXPECT_TRUE(plant.vehicles()[0].watch.failsafe);
  EXPECT_THROW(plant.control_for(1, u), std::out_of_range);
}

TEST(Failsafe, DivingVehicleWithoutControlsRecoversInsteadOfHittingTheGround) {
  // Diving at 8 m/s from 5 m, last control u3 = -10: held, it would reach the 1 m floor in
  // about 0.4 s. The plant holds the altitude instead and damps speed and turn rate.
  const Scenario s = one_uav(5.0, -8.0);
  Plant plant(s);
  const std::vector<std::optional<InputVector>> fresh{InputVector(0.0, 0.0, -10.0)};
  const std::vector<std::optional<InputVector>> none{std::nullopt};
  plant.step(fresh);
  double min_rz = plant.vehicles()[0].x[kRz];
  for (int k = 0; k < 1000; ++k) {
    plant.step(none);
    min_rz = std::min(min_rz, plant.vehicles()[0].x[kRz]);
    ASSERT_EQ(plant.vehicles()[0].status, VehicleStatus::kActive) << k;
  }
  const PlantVehicle& v = plant.vehicles()[0];
  EXPECT_GT(min_rz, s.params.rz_min);
  EXPECT_TRUE(v.watch.failsafe);
  EXPECT_NEAR(v.x[kRz], 20.0, 0.05);
  EXPECT_NEAR(v.x[kVz], 0.0, 0.05);
  EXPECT_LT(std::abs(v.x[kV]), 8.0 * std::exp(-0.5 * 9.0) * 1.01);
  EXPECT_LT(std::abs(v.x[kOmega]), 1e-6);
}

TEST(Failsafe, SummaryEventsMarkEntryAndExit) {
  Scenario s = one_uav(20.0, 0.0);
  s.params.t_end = 1.5;
  Plant plant(s);
  SwarmGuidance guidance(s);
  RunMetrics metrics(s);
  TickRecord record;
  std::vector<InputVector> controls;
  for (std::int64_t k = 0; k <= s.params.num_steps(); ++k) {
    guidance.decide(plant, record, controls);
    metrics.observe(record, false);
    if (k == s.params.num_steps()) break;
    std::vector<std::optional<InputVector>> slots{controls[0]};
    if (k >= 10 && k < 80) slots[0].reset();  // 70 ticks without a control
    plant.step(slots);
  }
  const nlohmann::json summary = metrics.summary();
  ASSERT_EQ(summary["events"].size(), 2u) << summary["events"].dump();
  // The 50th missing control (step of tick 59) enters; the record of tick 60 shows it.
  EXPECT_EQ(summary["events"][0]["event"], "failsafe_entered");
  EXPECT_DOUBLE_EQ(summary["events"][0]["t"].get<double>(), 0.60);
  EXPECT_EQ(summary["events"][1]["event"], "failsafe_left");
  EXPECT_DOUBLE_EQ(summary["events"][1]["t"].get<double>(), 0.81);
  EXPECT_EQ(summary["events"][1]["uav"], 1);
  EXPECT_EQ(summary["status"], "completed");  // a failsafe is not a vehicle fault
}

}  // namespace
}  // namespace swarm
