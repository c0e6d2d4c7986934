#include "common/obstacles.hpp"

#include <algorithm>
#include <cmath>

#include "common/repulsion.hpp"
#include "common/target_motion.hpp"

namespace swarm {

std::vector<ObstacleState> evaluate_obstacles(std::span<const ObstacleSpec> specs, double t) {
  std::vector<ObstacleState> out;
  out.reserve(specs.size());
  for (const ObstacleSpec& s : specs) {
    // The obstacle's (x, y) moves as a target with the same motion would.
    const TargetKinematics k = target_kinematics(TargetSpec{s.id, s.x, s.y, 0.0, s.motion}, t);
    ObstacleState o;
    o.id = s.id;
    o.shape = s.shape;
    o.centre = {k.pos.x(), k.pos.y(), s.shape == ObstacleSpec::Shape::kSphere ? s.z : 0.0};
    o.velocity = k.vel;
    o.radius = s.radius;
    o.height = s.height;
    o.clearance = s.clearance;
    out.push_back(o);
  }
  return out;
}

Eigen::Vector3d obstacle_repulsion(const Eigen::Vector3d& p,
                                   std::span<const ObstacleState> obstacles,
                                   const ObstacleRepulsionParams& params) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  if (params.kappa == 0.0) return f;
  const double cutoff = kGaussianCutoffScale * params.rs;
  const double two_rs2 = 2.0 * params.rs * params.rs;
  for (const ObstacleState& o : obstacles) {
    const SurfacePoint s = nearest_surface_point(o, p);
    if (!(s.distance > 0.0) || !(s.distance < cutoff)) continue;
    f += (params.kappa * std::exp(-(s.distance * s.distance) / two_rs2)) * (p - s.q);
  }
  return f;
}

}  // namespace swarm
