#include "common/envelope_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace swarm {

EnvelopeMetrics::EnvelopeMetrics(const Scenario& scenario)
    : scenario_(scenario), limits_(VehicleLimits::from_params(scenario.params)) {
  active_ = limits_.active || !scenario.obstacles.empty();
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
    const double v = s.x[kV];
    max_v_ = seen_ ? std::max(max_v_, v) : v;
    min_v_ = seen_ ? std::min(min_v_, v) : v;
    max_omega_ = std::max(max_omega_, std::abs(s.x[kOmega]));
    max_vz_ = std::max(max_vz_, std::abs(s.x[kVz]));
    if (!final_tick) max_u_ = max_u_.cwiseMax(s.u.cwiseAbs());
    seen_ = true;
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

nlohmann::json EnvelopeMetrics::summary() const {
  using nlohmann::json;
  const auto bound = [](double b) { return std::isfinite(b) ? json(b) : json(nullptr); };
  json out;
  out["limits"] = {
      {"v", {{"min", min_v_}, {"max", max_v_}, {"band", {bound(limits_.v_min), bound(limits_.v_max)}}}},
      {"omega", {{"max_abs", max_omega_}, {"bound", bound(limits_.omega_max)}}},
      {"vz", {{"max_abs", max_vz_}, {"bound", bound(limits_.vz_max)}}},
      {"u1", {{"max_abs", max_u_[0]}, {"bound", bound(limits_.u1_max)}}},
      {"u2", {{"max_abs", max_u_[1]}, {"bound", bound(limits_.u2_max)}}},
      {"u3", {{"max_abs", max_u_[2]}, {"bound", bound(limits_.u3_max)}}}};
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
