// msgs <-> model conversions: every field survives a round trip.
#include "middleware/conversions.hpp"

#include "common/limits.hpp"

#include <gtest/gtest.h>

namespace swarm::middleware {
namespace {

StateVector some_state() {
  StateVector x;
  x << 1.5, -2.25, 0.3, 4.0, -0.01, 12.5, 0.2;
  return x;
}

TEST(Conversions, VehicleStatusRoundTrips) {
  for (VehicleStatus s : {VehicleStatus::kActive, VehicleStatus::kFaultMinAltitude,
                          VehicleStatus::kLost, VehicleStatus::kFaultDiverged}) {
    EXPECT_EQ(from_msg(to_msg(s)), s);
  }
}

TEST(Conversions, UavStateRoundTrips) {
  UavStateSample s{7, 42, 0.42, some_state(), VehicleStatus::kFaultMinAltitude};
  const msgs::UavState m = to_msg(99, s);
  EXPECT_EQ(m.run_id(), 99u);
  EXPECT_EQ(m.rz(), 12.5);
  const UavStateSample back = from_msg(m);
  EXPECT_EQ(back.uav_id, 7);
  EXPECT_EQ(back.tick, 42);
  EXPECT_EQ(back.t, 0.42);
  EXPECT_EQ(back.x, s.x);
  EXPECT_EQ(back.status, s.status);
}

TEST(Conversions, RowRoundTrips) {
  RowSample s;
  s.tick = 5;
  s.row = DistanceRow{3, true, {1.0, 2.0, 3.0}, {4.5, 6.25}};
  s.body = {7.0, -8.5, 9.25};
  const msgs::TargetDistances m = to_msg(11, s);
  EXPECT_EQ(m.run_id(), 11u);
  const RowSample back = from_msg(m);
  EXPECT_EQ(back.tick, 5);
  EXPECT_EQ(back.row.uav_id, 3);
  EXPECT_TRUE(back.row.inside_area);
  EXPECT_EQ(back.row.gamma, s.row.gamma);
  EXPECT_EQ(back.row.distances, s.row.distances);
  EXPECT_EQ(back.body, s.body);
}

TEST(Conversions, PoseRoundTrips) {
  const StateVector x = some_state();
  const msgs::Pose m = to_pose(1, 9, 4, x, {7.0, 8.0, 9.0});
  const PoseSample back = from_msg(m);
  EXPECT_EQ(back.tick, 9);
  EXPECT_EQ(back.body.id, 4);
  EXPECT_EQ(back.body.p, body_position(x));
  EXPECT_EQ(back.body.gamma, Eigen::Vector3d(7.0, 8.0, 9.0));
  EXPECT_EQ(back.theta, x[kTheta]);
  EXPECT_EQ(back.v, x[kV]);
  EXPECT_EQ(back.vz, x[kVz]);
}

TEST(Conversions, ControlRoundTrips) {
  ControlSample c;
  c.uav_id = 2;
  c.tick = 17;
  c.round = 3;
  c.u = InputVector(0.5, -1.5, 2.5);
  c.assigned_target = 1;
  c.assignment_digest = 0xdeadbeefcafeull;
  c.table_rows = 2;
  c.table_missing = 1;
  c.table_age_sum = 7;
  c.table_age_max = 4;
  c.table_assignment.entries = {{2, 1}, {5, -1}, {9, 0}};
  const ControlSample back = from_msg(to_msg(5, c));
  EXPECT_EQ(back.uav_id, 2);
  EXPECT_EQ(back.tick, 17);
  EXPECT_EQ(back.round, 3);
  EXPECT_EQ(back.u, c.u);
  EXPECT_EQ(back.assigned_target, 1);
  EXPECT_EQ(back.assignment_digest, c.assignment_digest);
  EXPECT_EQ(back.table_rows, 2);
  EXPECT_EQ(back.table_missing, 1);
  EXPECT_EQ(back.table_age_sum, 7);
  EXPECT_EQ(back.table_age_max, 4);
  ASSERT_EQ(back.table_assignment.entries.size(), 3u);
  EXPECT_EQ(back.table_assignment.entries[1].uav_id, 5);
  EXPECT_EQ(back.table_assignment.entries[1].target_index, -1);
  EXPECT_EQ(back.table_assignment.entries[2].target_index, 0);
}

TEST(Conversions, TickInfoRoundTrips) {
  TickAnnouncement t{12, 0.12, 1, {1, 3, 4}, false};
  const TickAnnouncement back = from_msg(to_msg(8, t));
  EXPECT_EQ(back.tick, 12);
  EXPECT_EQ(back.t, 0.12);
  EXPECT_EQ(back.round, 1);
  EXPECT_EQ(back.roster, t.roster);
  EXPECT_FALSE(back.finished);
}

TEST(Conversions, RunPhases) {
  EXPECT_EQ(from_msg(msgs::RUN_GATHERING), RunPhaseSeen::kGathering);
  EXPECT_EQ(from_msg(msgs::RUN_RUNNING), RunPhaseSeen::kRunning);
  EXPECT_EQ(from_msg(msgs::RUN_FINISHED), RunPhaseSeen::kFinished);
}

TEST(Conversions, ScenarioInfoRoundTripsAndRejectsABadLease) {
  const Scenario scenario = load_scenario("paper_fig5");
  const msgs::ScenarioInfo info = to_scenario_info(77, scenario, RunMode::kRealtime, 0.5);
  EXPECT_EQ(info.num_uavs(), static_cast<int>(scenario.uavs.size()));
  const RunDescription run = from_scenario_info(info);
  EXPECT_EQ(run.run_id, 77u);
  EXPECT_EQ(run.mode, RunMode::kRealtime);
  EXPECT_EQ(run.liveliness_lease_s, 0.5);
  EXPECT_EQ(run.scenario.name, scenario.name);
  EXPECT_EQ(run.scenario.uavs.size(), scenario.uavs.size());
  msgs::ScenarioInfo bad = info;
  bad.liveliness_lease_s(0.0);
  EXPECT_THROW(from_scenario_info(bad), std::invalid_argument);
  bad = info;
  bad.mode("sometimes");
  EXPECT_THROW(from_scenario_info(bad), std::invalid_argument);
}

// common/limits.hpp: what the wire cannot carry is refused before anything is sent, naming
// the key; the in-process path is not bounded by it.
TEST(Conversions, ScenarioInfoRefusesWhatTheWireCannotCarry) {
  const Scenario base = load_scenario("paper_fig5");
  auto refused_key = [](const Scenario& s) -> std::string {
    try {
      (void)to_scenario_info(1, s, RunMode::kLockstep, 1.0);
    } catch (const ScenarioError& e) {
      return e.key();
    }
    return "(accepted)";
  };
  Scenario s = base;
  s.name = std::string(limits::kMaxName, 'n');
  EXPECT_EQ(refused_key(s), "(accepted)");
  EXPECT_EQ(from_scenario_info(to_scenario_info(1, s, RunMode::kLockstep, 1.0)).scenario.name, s.name);
  s.name.push_back('n');
  EXPECT_EQ(refused_key(s), "name");
  s = base;
  s.targets.resize(limits::kMaxTargets + 1, base.targets.front());
  EXPECT_EQ(refused_key(s), "targets");
  s = base;
  s.uavs.resize(limits::kMaxUavs + 1, base.uavs.front());
  EXPECT_EQ(refused_key(s), "uavs");
  s = base;
  s.description = std::string(limits::kMaxScenarioText, 'd');
  EXPECT_EQ(refused_key(s), "");
}

// The owner table crosses the wire in RunStatus: uav id and participant, in id order.
TEST(Conversions, OwnersRoundTripThroughRunStatus) {
  const SenderKey a{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const SenderKey b{0xff};
  msgs::RunStatus st;
  st.live_uavs({to_live_uav(2, a), to_live_uav(5, b), to_live_uav(2, b)});  // 2 repeated
  const std::map<int, SenderKey> owners = owners_from_msg(st);
  EXPECT_EQ(owners, (std::map<int, SenderKey>{{2, a}, {5, b}}));  // the first of a repeat
  EXPECT_TRUE(owners_from_msg(msgs::RunStatus{}).empty());
}

}  // namespace
}  // namespace swarm::middleware
