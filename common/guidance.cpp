#include "common/guidance.hpp"

#include <algorithm>
#include <cmath>

namespace swarm {

GuidanceConfig GuidanceConfig::from_scenario(const Scenario& scenario) {
  const ScenarioParams& p = scenario.params;
  GuidanceConfig c;
  c.sensor = SensorGeometry::from_phi_deg(p.phi_deg);
  c.vehicle = VehicleParams{p.m, p.J};
  c.gains = ControllerGains{p.k1, p.gain_matrix()};
  c.repulsion = RepulsionParams{p.repulsion, p.kappa,    p.rs, {p.psi[0], p.psi[1], p.psi[2]},
                                p.psi_mode,  p.S};
  c.rz_min = p.rz_min;
  c.assignment = p.assignment;
  c.num_targets = static_cast<int>(scenario.targets.size());
  c.limits = VehicleLimits::from_params(p);
  c.governor = governor_radii(c.limits, p.k1, p.k2);
  for (const UavSpec& u : scenario.uavs) {  // sorted by id
    if (!u.limits.any()) continue;
    const VehicleLimits own = VehicleLimits::for_uav(p, u);
    if (own == c.limits) continue;
    c.uav_limits.push_back(UavLimitSet{u.id, own, governor_radii(own, p.k1, p.k2)});
  }
  c.obstacles = scenario.obstacles;
  c.obstacle_repulsion = ObstacleRepulsionParams{p.obstacle_kappa, p.obstacle_rs};
  c.dt = p.dt;
  return c;
}

const UavLimitSet* GuidanceConfig::own_limits(int uav_id) const {
  if (uav_limits.empty()) return nullptr;
  const auto it = std::lower_bound(uav_limits.begin(), uav_limits.end(), uav_id,
                                   [](const UavLimitSet& s, int id) { return s.id < id; });
  return it != uav_limits.end() && it->id == uav_id ? &*it : nullptr;
}

const VehicleLimits& GuidanceConfig::limits_for(int uav_id) const {
  const UavLimitSet* own = own_limits(uav_id);
  return own != nullptr ? own->limits : limits;
}

const GovernorRadii& GuidanceConfig::governor_for(int uav_id) const {
  const UavLimitSet* own = own_limits(uav_id);
  return own != nullptr ? own->governor : governor;
}

double footprint_distance(const Eigen::Vector3d& gamma, const TargetKinematics& target) {
  const double dx = gamma.x() - target.pos.x();
  const double dy = gamma.y() - target.pos.y();
  return std::sqrt(dx * dx + dy * dy);
}

DistanceReport make_distance_report(int uav_id, const Eigen::Vector3d& gamma,
                                    const TargetField& field) {
  DistanceReport r;
  r.uav_id = uav_id;
  r.inside_area = field.area.contains(gamma.x(), gamma.y());
  r.distances.reserve(field.targets.size());
  for (const TargetKinematics& target : field.targets) {
    r.distances.push_back(footprint_distance(gamma, target));
  }
  return r;
}

NeighbourBody as_neighbour(int uav_id, const StateVector& x, const SensorGeometry& sensor) {
  return NeighbourBody{uav_id, body_position(x), footprint_output(x, sensor)};
}

GuidanceResult compute_guidance(int uav_id, double altitude_cmd, const StateVector& x,
                                int target_index, const TargetField& field,
                                std::span<const NeighbourBody> neighbours,
                                const GuidanceConfig& config) {
  GuidanceResult out;
  out.target_index = target_index;
  out.ref = reference_for(field, target_index, altitude_cmd);
  out.Fr = repulsion_force(as_neighbour(uav_id, x, config.sensor), neighbours, config.repulsion);
  const VehicleLimits& limits = config.limits_for(uav_id);
  if (config.obstacles.empty() && !limits.active) {
    out.control = compute_control(x, out.ref, out.Fr, config.sensor, config.vehicle, config.gains,
                                  config.rz_min);
    return out;
  }
  std::vector<ObstacleState> now, next;
  if (!config.obstacles.empty()) {
    now = evaluate_obstacles(config.obstacles, field.t);
    next = evaluate_obstacles(config.obstacles, field.t + config.dt);
    out.Fr += obstacle_repulsion(body_position(x), now, config.obstacle_repulsion);
  }
  out.control = governed_control(x, out.ref, out.Fr, config.sensor, config.vehicle, config.gains,
                                 config.rz_min, limits, config.governor_for(uav_id), config.dt);
  if (!next.empty() && out.control.status == ControlStatus::kOk) {
    out.control.u = barrier_filter(x, out.control.u, now, next, limits, config.vehicle,
                                   config.dt, config.rz_min);
  }
  return out;
}

}  // namespace swarm
