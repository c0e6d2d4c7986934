#pragma once
// Obstacles of MODEL.md §12: where each one is at time t, the nearest point of its solid to
// a body, and the repulsion term the paper's form gives it,
//   F_o(p) = Σ_o κ_o exp(−d_o(p)² / (2 rs_o²)) (p − q_o(p)),
// with q_o(p) the point of obstacle o nearest to the body position p and d_o = ‖p − q_o‖.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "common/obstacle_geometry.hpp"
#include "common/scenario.hpp"

namespace swarm {

/// Every obstacle of `specs` at time t [s] (moving ones as targets move, common/target_motion).
std::vector<ObstacleState> evaluate_obstacles(std::span<const ObstacleSpec> specs, double t);

struct ObstacleRepulsionParams {
  double kappa = 0.0;  ///< [1/s^2] κ_o
  double rs = 1.0;     ///< [m] rs_o > 0; an obstacle farther than 9 rs_o contributes nothing
};

/// F_o of the body at p [m/s^2] from `obstacles`, summed in their order (sorted by id).
/// Obstacles at distance >= 9 rs_o, or with p inside (d <= 0), contribute nothing.
Eigen::Vector3d obstacle_repulsion(const Eigen::Vector3d& p,
                                   std::span<const ObstacleState> obstacles,
                                   const ObstacleRepulsionParams& params);

}  // namespace swarm
