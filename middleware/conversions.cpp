#include "middleware/conversions.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <type_traits>

#include "common/limits.hpp"
#include "common/scenario_yaml.hpp"

namespace swarm::middleware {

// The IDL's bounds and common/limits.hpp are the same numbers.
static_assert(msgs::MAX_UAVS == limits::kMaxUavs);
static_assert(msgs::MAX_TARGETS == limits::kMaxTargets);
static_assert(static_cast<std::size_t>(msgs::MAX_SCENARIO_TEXT) == limits::kMaxScenarioText);
static_assert(static_cast<std::size_t>(msgs::MAX_NAME) == limits::kMaxName);
static_assert(static_cast<std::size_t>(msgs::MAX_MODE) == limits::kMaxMode);
static_assert(std::remove_cvref_t<decltype(msgs::ScenarioInfo{}.name())>::max_size == limits::kMaxName);
static_assert(std::remove_cvref_t<decltype(msgs::ScenarioInfo{}.mode())>::max_size == limits::kMaxMode);

msgs::VehicleStatus to_msg(VehicleStatus s) {
  switch (s) {
    case VehicleStatus::kActive: return msgs::ACTIVE;
    case VehicleStatus::kFaultMinAltitude: return msgs::FAULT_MIN_ALTITUDE;
    case VehicleStatus::kLost: return msgs::LOST;
    case VehicleStatus::kFaultDiverged: return msgs::FAULT_DIVERGED;
  }
  return msgs::LOST;
}

VehicleStatus from_msg(msgs::VehicleStatus s) {
  switch (s) {
    case msgs::ACTIVE: return VehicleStatus::kActive;
    case msgs::FAULT_MIN_ALTITUDE: return VehicleStatus::kFaultMinAltitude;
    case msgs::LOST: return VehicleStatus::kLost;
    case msgs::FAULT_DIVERGED: return VehicleStatus::kFaultDiverged;
  }
  return VehicleStatus::kLost;
}

msgs::UavState to_msg(std::uint64_t run_id, const UavStateSample& s) {
  msgs::UavState m;
  m.uav_id(s.uav_id);
  m.run_id(run_id);
  m.tick(s.tick);
  m.t(s.t);
  m.rx(s.x[kRx]);
  m.ry(s.x[kRy]);
  m.theta(s.x[kTheta]);
  m.v(s.x[kV]);
  m.omega(s.x[kOmega]);
  m.rz(s.x[kRz]);
  m.vz(s.x[kVz]);
  m.status(to_msg(s.status));
  return m;
}

UavStateSample from_msg(const msgs::UavState& m) {
  UavStateSample s;
  s.uav_id = m.uav_id();
  s.tick = m.tick();
  s.t = m.t();
  s.x << m.rx(), m.ry(), m.theta(), m.v(), m.omega(), m.rz(), m.vz();
  s.status = from_msg(m.status());
  return s;
}

msgs::TargetDistances to_msg(std::uint64_t run_id, const RowSample& s) {
  msgs::TargetDistances m;
  m.uav_id(s.row.uav_id);
  m.run_id(run_id);
  m.tick(s.tick);
  m.inside_area(s.row.inside_area);
  m.gamma_x(s.row.gamma.x());
  m.gamma_y(s.row.gamma.y());
  m.gamma_z(s.row.gamma.z());
  m.distances(s.row.distances);
  m.rx(s.body.x());
  m.ry(s.body.y());
  m.rz(s.body.z());
  return m;
}

RowSample from_msg(const msgs::TargetDistances& m) {
  RowSample s;
  s.tick = m.tick();
  s.row = DistanceRow{m.uav_id(), m.inside_area(), {m.gamma_x(), m.gamma_y(), m.gamma_z()},
                      m.distances()};
  s.body = {m.rx(), m.ry(), m.rz()};
  return s;
}

msgs::Pose to_pose(std::uint64_t run_id, std::int64_t tick, int uav_id, const StateVector& x,
                   const Eigen::Vector3d& gamma) {
  msgs::Pose m;
  m.uav_id(uav_id);
  m.run_id(run_id);
  m.tick(tick);
  m.rx(x[kRx]);
  m.ry(x[kRy]);
  m.rz(x[kRz]);
  m.theta(x[kTheta]);
  m.v(x[kV]);
  m.vz(x[kVz]);
  m.gamma_x(gamma.x());
  m.gamma_y(gamma.y());
  m.gamma_z(gamma.z());
  return m;
}

PoseSample from_msg(const msgs::Pose& m) {
  PoseSample s;
  s.tick = m.tick();
  s.body = NeighbourBody{m.uav_id(), {m.rx(), m.ry(), m.rz()}, {m.gamma_x(), m.gamma_y(), m.gamma_z()}};
  s.theta = m.theta();
  s.v = m.v();
  s.vz = m.vz();
  return s;
}

msgs::Control to_msg(std::uint64_t run_id, const ControlSample& c) {
  msgs::Control m;
  m.uav_id(c.uav_id);
  m.run_id(run_id);
  m.tick(c.tick);
  m.round(c.round);
  m.u1(c.u[0]);
  m.u2(c.u[1]);
  m.u3(c.u[2]);
  m.assigned_target(c.assigned_target);
  m.assignment_digest(c.assignment_digest);
  m.table_rows(c.table_rows);
  m.table_missing(c.table_missing);
  m.table_age_sum(c.table_age_sum);
  m.table_age_max(c.table_age_max);
  std::vector<msgs::TableAssignment> entries;
  entries.reserve(c.table_assignment.entries.size());
  for (const Assignment::Entry& e : c.table_assignment.entries) {
    msgs::TableAssignment a;
    a.uav_id(e.uav_id);
    a.target_index(e.target_index);
    entries.push_back(a);
  }
  m.table_assignment(std::move(entries));
  return m;
}

ControlSample from_msg(const msgs::Control& m) {
  ControlSample c;
  c.uav_id = m.uav_id();
  c.tick = m.tick();
  c.round = m.round();
  c.u = InputVector(m.u1(), m.u2(), m.u3());
  c.assigned_target = m.assigned_target();
  c.assignment_digest = m.assignment_digest();
  c.table_rows = m.table_rows();
  c.table_missing = m.table_missing();
  c.table_age_sum = m.table_age_sum();
  c.table_age_max = m.table_age_max();
  c.table_assignment.entries.reserve(m.table_assignment().size());
  for (const msgs::TableAssignment& a : m.table_assignment()) {
    c.table_assignment.entries.push_back({a.uav_id(), a.target_index()});
  }
  return c;
}

msgs::TickInfo to_msg(std::uint64_t run_id, const TickAnnouncement& t) {
  msgs::TickInfo m;
  m.run_id(run_id);
  m.tick(t.tick);
  m.t(t.t);
  m.round(t.round);
  m.roster(std::vector<std::int32_t>(t.roster.begin(), t.roster.end()));
  m.finished(t.finished);
  return m;
}

TickAnnouncement from_msg(const msgs::TickInfo& m) {
  TickAnnouncement t;
  t.tick = m.tick();
  t.t = m.t();
  t.round = m.round();
  t.roster.assign(m.roster().begin(), m.roster().end());
  t.finished = m.finished();
  return t;
}

RunPhaseSeen from_msg(msgs::RunPhase phase) {
  switch (phase) {
    case msgs::RUN_GATHERING: return RunPhaseSeen::kGathering;
    case msgs::RUN_RUNNING: return RunPhaseSeen::kRunning;
    case msgs::RUN_FINISHED: return RunPhaseSeen::kFinished;
  }
  return RunPhaseSeen::kNone;
}

SenderKey sender_key(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  SenderKey key{};
  std::copy(std::begin(prefix.value), std::end(prefix.value), key.begin());
  return key;
}

msgs::LiveUav to_live_uav(int uav_id, const SenderKey& owner) {
  msgs::LiveUav live;
  live.uav_id(uav_id);
  std::copy(owner.begin(), owner.end(), live.participant().begin());
  return live;
}

std::map<int, SenderKey> owners_from_msg(const msgs::RunStatus& st) {
  std::map<int, SenderKey> owners;
  for (const msgs::LiveUav& live : st.live_uavs()) {
    SenderKey key{};
    std::copy(live.participant().begin(), live.participant().end(), key.begin());
    owners.emplace(live.uav_id(), key);  // a repeated id: the first one counts
  }
  return owners;
}

msgs::ScenarioInfo to_scenario_info(std::uint64_t run_id, const Scenario& scenario, RunMode mode,
                                    double liveliness_lease_s) {
  msgs::ScenarioInfo info;
  info.run_id(run_id);
  info.name(scenario.name);
  require_wire_limits(scenario);
  std::string text = scenario_to_yaml(scenario);
  if (text.size() > limits::kMaxScenarioText) {
    throw ScenarioError(scenario.source, 0, "",
                        "the scenario text is " + std::to_string(text.size()) +
                            " bytes: a distributed run carries at most " +
                            std::to_string(limits::kMaxScenarioText) + " (use swarm run --in-process)");
  }
  info.scenario_yaml(std::vector<std::uint8_t>(text.begin(), text.end()));
  info.mode(std::string(to_string(mode)));
  info.num_uavs(static_cast<std::int32_t>(scenario.uavs.size()));
  info.liveliness_lease_s(liveliness_lease_s);
  return info;
}

RunDescription from_scenario_info(const msgs::ScenarioInfo& info) {
  RunDescription run;
  run.run_id = info.run_id();
  const std::vector<std::uint8_t>& bytes = info.scenario_yaml();
  run.scenario = parse_scenario(std::string(bytes.begin(), bytes.end()),
                                "ScenarioInfo(" + info.name().to_string() + ")");
  run.mode = parse_run_mode(info.mode().to_string());
  run.liveliness_lease_s = info.liveliness_lease_s();
  if (!(run.liveliness_lease_s > 0.0) || !(run.liveliness_lease_s <= 3600.0)) {
    throw std::invalid_argument("liveliness lease " + std::to_string(run.liveliness_lease_s) +
                                " s is not in (0, 3600]");
  }
  return run;
}

}  // namespace swarm::middleware
