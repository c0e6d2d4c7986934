#pragma once
// msgs <-> model: the one place where the processes (swarm-sim, SwarmAgent) turn wire samples
// (idl/swarm_msgs.idl) into model values and back. Field for field; units as in the IDL.
// Nothing here validates (the Inbox and the processes do), except from_scenario_info, which
// parses and throws. Pure functions, never throw unless stated.

#include <fastdds/rtps/common/GuidPrefix_t.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "agent/duplicate_check.hpp"  // RunPhaseSeen
#include "agent/inbox.hpp"            // RowSample, PoseSample
#include "common/scenario.hpp"
#include "common/vehicle_state.hpp"
#include "idl/swarm_msgs.h"
#include "middleware/qos_sizing.hpp"  // RunMode

namespace swarm::middleware {

/// A UavState sample: the state of one UAV at tick k.
struct UavStateSample {
  int uav_id = 0;
  std::int64_t tick = 0;
  double t = 0.0;  ///< [s]
  StateVector x = StateVector::Zero();
  VehicleStatus status = VehicleStatus::kActive;
};

/// A Control sample: the agent's answer to tick k, round r.
struct ControlSample {
  int uav_id = 0;
  std::int64_t tick = 0;
  std::int32_t round = 0;
  InputVector u = InputVector::Zero();
  int assigned_target = -1;  ///< target index, -1 = centroid
  std::uint64_t assignment_digest = 0;
  /// The table it was decided on (MODEL.md §9): rows of others, roster members missing,
  /// the rows' age sum and largest age [ticks].
  std::int32_t table_rows = 0, table_missing = 0, table_age_sum = 0, table_age_max = 0;
  /// Under emulated links only: that table's assignment, one entry per UAV in it (else empty).
  Assignment table_assignment;
};

/// A TickInfo sample.
struct TickAnnouncement {
  std::int64_t tick = 0;
  double t = 0.0;  ///< [s]
  std::int32_t round = 0;
  std::vector<int> roster;  ///< increasing ids
  bool finished = false;
};

/// The run a ScenarioInfo describes.
struct RunDescription {
  std::uint64_t run_id = 0;
  Scenario scenario;
  RunMode mode = RunMode::kLockstep;
  double liveliness_lease_s = 0.0;  ///< [s]
};

msgs::VehicleStatus to_msg(VehicleStatus s);
VehicleStatus from_msg(msgs::VehicleStatus s);

msgs::UavState to_msg(std::uint64_t run_id, const UavStateSample& s);
UavStateSample from_msg(const msgs::UavState& s);

msgs::TargetDistances to_msg(std::uint64_t run_id, const RowSample& s);
RowSample from_msg(const msgs::TargetDistances& s);

/// Pose of UAV `uav_id` with state x and footprint gamma at tick k.
msgs::Pose to_pose(std::uint64_t run_id, std::int64_t tick, int uav_id, const StateVector& x,
                   const Eigen::Vector3d& gamma);
PoseSample from_msg(const msgs::Pose& s);

msgs::Control to_msg(std::uint64_t run_id, const ControlSample& c);
ControlSample from_msg(const msgs::Control& c);

msgs::TickInfo to_msg(std::uint64_t run_id, const TickAnnouncement& t);
TickAnnouncement from_msg(const msgs::TickInfo& t);

RunPhaseSeen from_msg(msgs::RunPhase phase);

/// The inbox's key of a participant (its GUID prefix bytes).
SenderKey sender_key(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);

/// One entry of RunStatus.live_uavs: a UAV and its agent's participant (its owner).
msgs::LiveUav to_live_uav(int uav_id, const SenderKey& owner);
/// RunStatus.live_uavs as the owner table: uav id -> its agent's participant.
std::map<int, SenderKey> owners_from_msg(const msgs::RunStatus& st);

/// The ScenarioInfo of a run (the scenario as YAML, overrides applied).
msgs::ScenarioInfo to_scenario_info(std::uint64_t run_id, const Scenario& scenario, RunMode mode,
                                    double liveliness_lease_s);
/// Parses a ScenarioInfo. Throws (ScenarioError, std::invalid_argument) on an unusable one:
/// bad YAML, unknown mode, a lease outside (0, 3600] s.
RunDescription from_scenario_info(const msgs::ScenarioInfo& info);

}  // namespace swarm::middleware
