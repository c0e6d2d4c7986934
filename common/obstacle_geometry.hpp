#pragma once
// Obstacle geometry of MODEL.md §12 (no motion, no I/O): an obstacle at one instant, the
// nearest point of its solid to a body and the clearance margin h_o the barrier keeps >= 0.

#include <Eigen/Core>

#include "common/scenario.hpp"  // ObstacleSpec::Shape

namespace swarm {

/// One obstacle at one instant.
struct ObstacleState {
  int id = 0;
  ObstacleSpec::Shape shape = ObstacleSpec::Shape::kCylinder;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< [m] sphere centre; cylinder (x, y, 0)
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  ///< [m/s] horizontal
  double radius = 0.0, height = 0.0, clearance = 0.0;  ///< [m]
};

/// The point of the solid obstacle nearest to p and the distance to it: > 0 outside,
/// 0 on the surface, minus the depth (distance to the surface) inside.
struct SurfacePoint {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  ///< [m]
  double distance = 0.0;                        ///< [m]
};
SurfacePoint nearest_surface_point(const ObstacleState& o, const Eigen::Vector3d& p);

/// h_o(p) = distance to the solid − clearance [m]: the barrier keeps it >= 0.
double clearance_margin(const ObstacleState& o, const Eigen::Vector3d& p);

}  // namespace swarm
