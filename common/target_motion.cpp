#include "common/target_motion.hpp"

#include <cmath>
#include <numbers>

namespace swarm {

TargetKinematics target_kinematics(const TargetSpec& target, double t) {
  TargetKinematics k;
  const TargetMotionSpec& m = target.motion;
  switch (m.type) {
    case TargetMotionSpec::Type::kStatic:
      k.pos = {target.x, target.y};
      break;
    case TargetMotionSpec::Type::kConstantVelocity:
      k.pos = {target.x + m.vx * t, target.y + m.vy * t};
      k.vel = {m.vx, m.vy};
      break;
    case TargetMotionSpec::Type::kCircle: {
      const double a = m.omega * t + m.phase_deg * std::numbers::pi / 180.0;
      const double c = std::cos(a), s = std::sin(a);
      k.pos = {target.x + m.radius * c, target.y + m.radius * s};
      k.vel = {-m.radius * m.omega * s, m.radius * m.omega * c};
      k.acc = {-m.radius * m.omega * m.omega * c, -m.radius * m.omega * m.omega * s};
      break;
    }
  }
  return k;
}

TargetField evaluate_targets(const Scenario& scenario, double t) {
  TargetField field;
  field.t = t;
  field.targets.reserve(scenario.targets.size());
  for (const TargetSpec& target : scenario.targets) {
    field.targets.push_back(target_kinematics(target, t));
    field.centroid.pos += field.targets.back().pos;
    field.centroid.vel += field.targets.back().vel;
    field.centroid.acc += field.targets.back().acc;
  }
  const double m = static_cast<double>(field.targets.size());
  field.centroid.pos /= m;
  field.centroid.vel /= m;
  field.centroid.acc /= m;
  field.area = SearchArea{field.centroid.pos.x(), field.centroid.pos.y(), scenario.params.D_l,
                          scenario.params.D_w};
  return field;
}

Reference reference_for(const TargetField& field, int target_index, double altitude_cmd) {
  const TargetKinematics& k = target_index == kCentroid
                                  ? field.centroid
                                  : field.targets.at(static_cast<std::size_t>(target_index));
  Reference ref;
  ref.R = {k.pos.x(), k.pos.y(), altitude_cmd};
  ref.Rd = {k.vel.x(), k.vel.y(), 0.0};
  ref.Rdd = {k.acc.x(), k.acc.y(), 0.0};
  return ref;
}

}  // namespace swarm
