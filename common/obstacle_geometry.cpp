#include "common/obstacle_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace swarm {

SurfacePoint nearest_surface_point(const ObstacleState& o, const Eigen::Vector3d& p) {
  SurfacePoint out;
  if (o.shape == ObstacleSpec::Shape::kSphere) {
    const Eigen::Vector3d d = p - o.centre;
    const double n = d.norm();
    out.distance = n - o.radius;
    out.q = n > 0.0 ? Eigen::Vector3d(o.centre + (o.radius / n) * d)
                    : Eigen::Vector3d(o.centre + Eigen::Vector3d(o.radius, 0.0, 0.0));
    return out;
  }
  // Cylinder: disc of `radius` around the axis, z in [0, height].
  const Eigen::Vector2d radial = p.head<2>() - o.centre.head<2>();
  const double r = radial.norm();
  const double over = r - o.radius;      // > 0 outside the mantle
  const double above = p.z() - o.height;  // > 0 above the top
  if (over <= 0.0 && above <= 0.0 && p.z() >= 0.0) {
    // Inside: the nearer of the mantle and the top.
    out.distance = std::max(over, above);
    out.q = p;
    if (over >= above) {
      const Eigen::Vector2d dir = r > 0.0 ? Eigen::Vector2d(radial / r) : Eigen::Vector2d(1.0, 0.0);
      out.q.head<2>() = o.centre.head<2>() + o.radius * dir;
    } else {
      out.q.z() = o.height;
    }
    return out;
  }
  out.q = p;
  if (over > 0.0) out.q.head<2>() = o.centre.head<2>() + (o.radius / r) * radial;
  out.q.z() = std::clamp(p.z(), 0.0, o.height);
  out.distance = (p - out.q).norm();
  return out;
}

double clearance_margin(const ObstacleState& o, const Eigen::Vector3d& p) {
  return nearest_surface_point(o, p).distance - o.clearance;
}

}  // namespace swarm
