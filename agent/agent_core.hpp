#pragma once
// The stock agent's decision at one tick, without any DDS: from its own state, the tick's
// distance table and its neighbours' poses to its assignment and control. It calls the same
// common/ and allocator/ functions as the in-process simulator (sim/swarm_guidance), in the
// same order, so a lockstep swarm of agents reproduces the in-process run bit for bit.

#include <Eigen/Core>
#include <map>
#include <span>
#include <vector>

#include "allocator/assignment.hpp"
#include "common/guidance.hpp"
#include "common/scenario.hpp"

namespace swarm {

/// One row of the distance table as it crosses the wire (TargetDistances).
struct DistanceRow {
  int uav_id = 0;
  bool inside_area = false;
  Eigen::Vector3d gamma = Eigen::Vector3d::Zero();  ///< [m] footprint Γ
  std::vector<double> distances;                    ///< [m] by target index
};

class AgentCore {
 public:
  /// Throws std::invalid_argument if `uav_id` is not a UAV of `scenario`.
  AgentCore(const Scenario& scenario, int uav_id);

  int uav_id() const { return uav_id_; }
  double altitude_cmd() const { return altitude_cmd_; }
  const GuidanceConfig& config() const { return config_; }
  const Scenario& scenario() const { return scenario_; }

  /// This UAV's row of the table at time t with state x.
  DistanceRow own_row(double t, const StateVector& x) const;

  /// Ids (ascending, without this UAV) whose poses this UAV needs at this tick: those whose
  /// footprints in `table` say they may be within the repulsion cut-off (may_be_neighbours;
  /// symmetric, so both ends of a pair pick each other). Empty without repulsion.
  std::vector<int> pose_peers(std::span<const DistanceRow> table,
                              const Eigen::Vector3d& own_gamma) const;

  /// Ids (ascending, without this UAV) that may become pose peers within `lead_ticks` ticks:
  /// may_be_neighbours with the cut-off widened, per pair, by lead_ticks x how much the
  /// pair's footprint separation changed since the previous tick (`previous_gamma`, by uav
  /// id; a pair without both previous footprints gets no widening). A superset of
  /// pose_peers(table, own_gamma). Why: addressing the Pose writer to a new recipient is a
  /// discovery round trip (a partition change); done when the pose is already needed, the
  /// recipient waits for it (measured: ticks of 50-90 ms instead of 8 ms at N = 10).
  std::vector<int> upcoming_pose_peers(std::span<const DistanceRow> table,
                                       const std::map<int, Eigen::Vector3d>& previous_gamma,
                                       const Eigen::Vector3d& own_gamma, double lead_ticks) const;

  struct Decision {
    Assignment assignment;  ///< the whole table's assignment (every agent computes the same)
    GuidanceResult guidance;
  };

  /// Decides tick t: assigns on `table` (any row order; must contain this UAV's row) and
  /// computes the control with `neighbours` (sorted by id; any superset of those in range).
  /// Throws std::invalid_argument on a malformed table (see assign_greedy).
  Decision decide(double t, const StateVector& x, std::span<const DistanceRow> table,
                  std::span<const NeighbourBody> neighbours) const;

 private:
  Scenario scenario_;
  int uav_id_;
  double altitude_cmd_ = 0.0;
  GuidanceConfig config_;
  double cutoff_;
};

}  // namespace swarm
