#pragma once
// Guidance of one UAV at one tick: its distance report, its reference from the assignment,
// its repulsion and its control. This is the single home of the per-UAV decision, used by
// the in-process simulator (sim/) and by each distributed agent (agent/) alike.

#include <Eigen/Core>
#include <span>

#include "allocator/assignment.hpp"
#include "common/controller.hpp"
#include "common/envelope.hpp"
#include "common/obstacles.hpp"
#include "common/footprint_output.hpp"
#include "common/repulsion.hpp"
#include "common/scenario.hpp"
#include "common/target_motion.hpp"
#include "common/vehicle_state.hpp"

namespace swarm {

/// A UAV whose resolved limits (VehicleLimits::for_uav) differ from the swarm-wide set.
struct UavLimitSet {
  int id = 0;
  VehicleLimits limits;
  GovernorRadii governor;
};

/// Everything constant over a run that the guidance needs, derived from a Scenario.
struct GuidanceConfig {
  SensorGeometry sensor;
  VehicleParams vehicle;
  ControllerGains gains;
  RepulsionParams repulsion;
  double rz_min = 0.0;  ///< [m]
  AssignmentMethod assignment = AssignmentMethod::kGreedy;
  int num_targets = 0;
  // MODEL.md §11-§12 (inactive limits and no obstacles: the law of §3 unchanged).
  VehicleLimits limits;   ///< the swarm-wide set (params.limits)
  GovernorRadii governor;  ///< its governor radii
  /// The UAVs with limits of their own that differ from `limits`, sorted by id (empty
  /// without per-UAV limits: every UAV flies `limits`).
  std::vector<UavLimitSet> uav_limits;
  std::vector<ObstacleSpec> obstacles;
  ObstacleRepulsionParams obstacle_repulsion;
  double dt = 0.01;  ///< [s]

  /// Throws std::invalid_argument if the scenario's φ is out of range (the loader checks).
  static GuidanceConfig from_scenario(const Scenario& scenario);

  /// UAV uav_id's resolved limits and governor radii: its entry of uav_limits, else the
  /// swarm-wide `limits` and `governor`.
  const VehicleLimits& limits_for(int uav_id) const;
  const GovernorRadii& governor_for(int uav_id) const;

 private:
  const UavLimitSet* own_limits(int uav_id) const;
};

/// Footprint-to-target xy distance [m]: sqrt(dx² + dy²).
double footprint_distance(const Eigen::Vector3d& gamma, const TargetKinematics& target);

/// The row a UAV contributes to the distance table: inside D by its footprint, and its
/// footprint's xy distance to every target (MODEL.md §5).
DistanceReport make_distance_report(int uav_id, const Eigen::Vector3d& gamma,
                                    const TargetField& field);

/// This UAV as a repulsion participant.
NeighbourBody as_neighbour(int uav_id, const StateVector& x, const SensorGeometry& sensor);

struct GuidanceResult {
  int target_index = kCentroid;  ///< what the assignment gave this UAV
  Reference ref;
  Eigen::Vector3d Fr = Eigen::Vector3d::Zero();  ///< [m/s^2]
  ControlResult control;
};

/// Reference, repulsion and control of UAV `uav_id` with state x and commanded altitude
/// `altitude_cmd`, given the tick's assignment of this UAV (`target_index`), the target
/// field, and its neighbours (sorted by id; any superset of those in range). Never throws
/// for finite inputs; a vehicle below the floor gets status kBelowAltitudeFloor and u = 0.
/// With obstacles, Fr includes their repulsion (obstacle_repulsion at field.t) and the control
/// passes the barrier filter; with limits the law is governed_control (MODEL.md §11-§12),
/// each with this UAV's own limits (config.limits_for(uav_id)).
GuidanceResult compute_guidance(int uav_id, double altitude_cmd, const StateVector& x,
                                int target_index, const TargetField& field,
                                std::span<const NeighbourBody> neighbours,
                                const GuidanceConfig& config);

}  // namespace swarm
