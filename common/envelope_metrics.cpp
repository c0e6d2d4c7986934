#include "common/envelope_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace swarm {

EnvelopeMetrics::EnvelopeMetrics(const Scenario& scenario)
    : scenario_(scenario), limits_(VehicleLimits::from_params(scenario.params)) {
  active_ = limits_.active || !scenario.obstacles.empty();
  own_.resize(scenario.uavs.size());
  own_extremes_.resize(scenario.uavs.size());
  for (std::size_t i = 0; i < scenario.uavs.size(); ++i) {
    if (!scenario.uavs[i].limits.any()) continue;
    const VehicleLimits l = VehicleLimits::for_uav(scenario.params, scenario.uavs[i]);
    if (l == limits_) continue;
    own_[i] = l;
    any_own_ = true;
    active_ = active_ || l.active;
  }
  trackers_.resize(scenario.uavs.size());
  clearance_.resize(scenario.obstacles.size());
}

void EnvelopeMetrics::observe_stuck(double t, const EnvelopeSample& s, Tracker& tr,
                                    std::vector<EnvelopeEvent>& events) const {
  const ScenarioParams& p = scenario_.params;
  const bool fresh = !tr.seen || s.target_index != tr.target;
  tr.seen = true;
  tr.target = s.target_index;
  // Progress: converged, a new reference, or the error fell stuck.progress below its best.
  if (fresh || s.error_xy <= p.converge_tol || s.error_xy < tr.best - p.stuck_progress) {
    tr.best = s.error_xy;
    tr.since = t;
    if (tr.stuck) events.push_back({t, s.id, "unstuck"});
    tr.stuck = false;
    return;
  }
  if (!tr.stuck && t - tr.since >= p.stuck_time) {
    tr.stuck = true;
    ++tr.stuck_count;
    events.push_back({t, s.id, "stuck"});
  }
}

void EnvelopeMetrics::observe(double t, bool final_tick, const std::vector<EnvelopeSample>& samples,
                              std::vector<EnvelopeEvent>& events) {
  if (!active_) return;
  const std::vector<ObstacleState> obstacles = evaluate_obstacles(scenario_.obstacles, t);
  for (std::size_t i = 0; i < samples.size() && i < trackers_.size(); ++i) {
    const EnvelopeSample& s = samples[i];
    if (!s.active) continue;
    (own_[i] ? own_extremes_[i] : swarm_).observe(s, final_tick);
    observe_stuck(t, s, trackers_[i], events);
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      const double h = clearance_margin(obstacles[o], body_position(s.x));
      Clearance& c = clearance_[o];
      if (h < c.margin) c = Clearance{h, t, s.id, c.breached};
      if (h < 0.0 && !c.breached) {
        c.breached = true;
        events.push_back({t, s.id, "obstacle_breach"});
      }
    }
  }
}

void EnvelopeMetrics::Extremes::observe(const EnvelopeSample& s, bool final_tick) {
  const double v = s.x[kV];
  max_v = seen ? std::max(max_v, v) : v;
  min_v = seen ? std::min(min_v, v) : v;
  max_omega = std::max(max_omega, std::abs(s.x[kOmega]));
  max_vz = std::max(max_vz, std::abs(s.x[kVz]));
  if (!final_tick) max_u = max_u.cwiseMax(s.u.cwiseAbs());
  seen = true;
}

nlohmann::json EnvelopeMetrics::Extremes::summary(const VehicleLimits& l) const {
  using nlohmann::json;
  const auto bound = [](double b) { return std::isfinite(b) ? json(b) : json(nullptr); };
  return {{"v", {{"min", min_v}, {"max", max_v}, {"band", {bound(l.v_min), bound(l.v_max)}}}},
          {"omega", {{"max_abs", max_omega}, {"bound", bound(l.omega_max)}}},
          {"vz", {{"max_abs", max_vz}, {"bound", bound(l.vz_max)}}},
          {"u1", {{"max_abs", max_u[0]}, {"bound", bound(l.u1_max)}}},
          {"u2", {{"max_abs", max_u[1]}, {"bound", bound(l.u2_max)}}},
          {"u3", {{"max_abs", max_u[2]}, {"bound", bound(l.u3_max)}}}};
}

nlohmann::json EnvelopeMetrics::summary() const {
  using nlohmann::json;
  json out;
  out["limits"] = swarm_.summary(limits_);
  if (any_own_) {
    json own = json::array();
    for (std::size_t i = 0; i < own_.size(); ++i) {
      if (!own_[i]) continue;
      json j = own_extremes_[i].summary(*own_[i]);
      j["uav"] = scenario_.uavs[i].id;
      own.push_back(std::move(j));
    }
    out["uav_limits"] = std::move(own);
  }
  json obstacles = json::array();
  for (std::size_t o = 0; o < scenario_.obstacles.size(); ++o) {
    const ObstacleSpec& spec = scenario_.obstacles[o];
    const Clearance& c = clearance_[o];
    const bool sphere = spec.shape == ObstacleSpec::Shape::kSphere;
    json j = {{"id", spec.id},
              {"shape", sphere ? "sphere" : "cylinder"},
              {"x", spec.x},
              {"y", spec.y},
              {"z", spec.z},
              {"radius", spec.radius},
              {"height", spec.height},
              {"clearance", spec.clearance},
              {"min_margin", std::isfinite(c.margin) ? json(c.margin) : json(nullptr)},
              {"min_margin_t", c.t},
              {"min_margin_uav", c.uav_id},
              {"breached", c.breached}};
    const TargetMotionSpec& m = spec.motion;
    if (m.type == TargetMotionSpec::Type::kStatic) j["motion"] = {{"type", "static"}};
    if (m.type == TargetMotionSpec::Type::kConstantVelocity)
      j["motion"] = {{"type", "constant_velocity"}, {"vx", m.vx}, {"vy", m.vy}};
    if (m.type == TargetMotionSpec::Type::kCircle)
      j["motion"] = {{"type", "circle"}, {"radius", m.radius}, {"omega", m.omega},
                     {"phase_deg", m.phase_deg}};
    obstacles.push_back(j);
  }
  out["obstacles"] = obstacles;
  json stuck = json::array();
  for (std::size_t i = 0; i < trackers_.size(); ++i) {
    if (trackers_[i].stuck_count == 0) continue;
    stuck.push_back({{"uav", scenario_.uavs[i].id},
                     {"times", trackers_[i].stuck_count},
                     {"stuck_at_end", trackers_[i].stuck}});
  }
  out["stuck"] = stuck;
  out["stuck_rule"] = {{"time", scenario_.params.stuck_time},
                       {"progress", scenario_.params.stuck_progress}};
  return out;
}

}  // namespace swarm
