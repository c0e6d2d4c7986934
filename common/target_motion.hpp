#pragma once
// Target motions and the references they induce (MODEL.md §3 and §5).
//
//   static:            T(t) = (x, y)
//   constant_velocity: T(t) = (x + vx t, y + vy t)
//   circle:            T(t) = (x + r cos(ω t + φ0), y + r sin(ω t + φ0)), (x, y) the centre
// with exact first and second derivatives. The centroid C is the mean of the targets'
// positions, velocities and accelerations, summed in target-id order.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "allocator/search_area.hpp"
#include "common/controller.hpp"
#include "common/scenario.hpp"

namespace swarm {

/// Horizontal kinematics of a target (or of the centroid) at one instant.
struct TargetKinematics {
  Eigen::Vector2d pos = Eigen::Vector2d::Zero();  ///< [m]
  Eigen::Vector2d vel = Eigen::Vector2d::Zero();  ///< [m/s]
  Eigen::Vector2d acc = Eigen::Vector2d::Zero();  ///< [m/s^2]
};

/// Kinematics of one target at time t [s].
TargetKinematics target_kinematics(const TargetSpec& target, double t);

/// Everything about the targets that the guidance of every UAV shares at one tick.
struct TargetField {
  double t = 0.0;                         ///< [s]
  std::vector<TargetKinematics> targets;  ///< by target index (targets sorted by id)
  TargetKinematics centroid;
  SearchArea area;                        ///< D centred at the centroid
};

/// Evaluates all targets, the centroid and D of `scenario` at time t. Requires at least one
/// target (the scenario loader guarantees it).
TargetField evaluate_targets(const Scenario& scenario, double t);

/// Reference of a UAV flying to target `target_index` (or kCentroid) at commanded altitude
/// `altitude_cmd` [m]: R = (Tx, Ty, altitude_cmd), R' = (Tvx, Tvy, 0), R'' = (Tax, Tay, 0).
Reference reference_for(const TargetField& field, int target_index, double altitude_cmd);

}  // namespace swarm
