#include "common/run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/neighbour_grid.hpp"

namespace swarm {

std::optional<ClosestPair> closest_pair(std::span<const NeighbourBody> bodies,
                                        double collect_radius,
                                        std::vector<std::pair<int, int>>* close_pairs) {
  if (bodies.size() < 2) return std::nullopt;
  std::vector<std::size_t> order(bodies.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return bodies[a].p.x() < bodies[b].p.x() ||
           (bodies[a].p.x() == bodies[b].p.x() && bodies[a].id < bodies[b].id);
  });
  ClosestPair best{std::numeric_limits<double>::infinity(), 0, 0};
  for (std::size_t ii = 0; ii < order.size(); ++ii) {
    const NeighbourBody& a = bodies[order[ii]];
    for (std::size_t jj = ii + 1; jj < order.size(); ++jj) {
      const NeighbourBody& b = bodies[order[jj]];
      const double window = std::max(best.distance, collect_radius);
      if (b.p.x() - a.p.x() > window) break;
      const double d = (a.p - b.p).norm();
      const int lo = std::min(a.id, b.id), hi = std::max(a.id, b.id);
      if (close_pairs != nullptr && d < collect_radius) close_pairs->emplace_back(lo, hi);
      if (d < best.distance ||
          (d == best.distance && std::pair(lo, hi) < std::pair(best.id_a, best.id_b))) {
        best = ClosestPair{d, lo, hi};
      }
    }
  }
  return best;
}

namespace {

bool all_finite(std::span<const NeighbourBody> bodies) {
  for (const NeighbourBody& b : bodies) {
    if (!b.p.allFinite()) return false;
  }
  return true;
}

// The next tick's grid reach over this tick's closest distance: the closest pair moves little
// in one tick; when it moved apart by more, the reach widens (find()).
constexpr double kReachMargin = 1.25;

// The grid's reach when no earlier distance is known: twice the mean spacing of the
// bodies' (x, y) bounding box.
double spacing_guess(std::span<const NeighbourBody> bodies) {
  double xmin = bodies[0].p.x(), xmax = xmin, ymin = bodies[0].p.y(), ymax = ymin;
  for (const NeighbourBody& b : bodies) {
    xmin = std::min(xmin, b.p.x());
    xmax = std::max(xmax, b.p.x());
    ymin = std::min(ymin, b.p.y());
    ymax = std::max(ymax, b.p.y());
  }
  const double area = std::max(xmax - xmin, 1.0) * std::max(ymax - ymin, 1.0);
  return 2.0 * std::sqrt(area / static_cast<double>(bodies.size()));
}

}  // namespace

std::optional<ClosestPair> ClosestPairFinder::grid_pass(
    std::span<const NeighbourBody> bodies, double reach, double collect_radius,
    std::vector<std::pair<int, int>>* close_pairs, WorkerPool* pool) {
  NeighbourGrid grid(reach);
  grid.rebuild(positions_);
  chunks_.resize(static_cast<std::size_t>(pool != nullptr ? pool->size() : 1));
  for (Chunk& c : chunks_) {  // a chunk may get no indices
    c.best = ClosestPair{std::numeric_limits<double>::infinity(), 0, 0};
    c.close.clear();
  }
  for_chunks(pool, bodies.size(), [&](std::size_t begin, std::size_t end, int chunk) {
    Chunk& out = chunks_[static_cast<std::size_t>(chunk)];
    for (std::size_t i = begin; i < end; ++i) {
      grid.query_unsorted(bodies[i].p, reach, out.candidates);
      const NeighbourBody& a = bodies[i];
      for (int c : out.candidates) {
        if (static_cast<std::size_t>(c) <= i) continue;  // each unordered pair once
        const NeighbourBody& b = bodies[static_cast<std::size_t>(c)];
        const double d = (a.p - b.p).norm();
        const int lo = std::min(a.id, b.id), hi = std::max(a.id, b.id);
        if (d < collect_radius) out.close.emplace_back(lo, hi);
        if (d < out.best.distance || (d == out.best.distance &&
                                      std::pair(lo, hi) < std::pair(out.best.id_a, out.best.id_b))) {
          out.best = ClosestPair{d, lo, hi};
        }
      }
    }
  });
  // (distance, id_a, id_b) is a total order: the chunks' minimum is the sequential one.
  ClosestPair best{std::numeric_limits<double>::infinity(), 0, 0};
  for (const Chunk& c : chunks_) {
    if (c.best.distance < best.distance ||
        (c.best.distance == best.distance &&
         std::pair(c.best.id_a, c.best.id_b) < std::pair(best.id_a, best.id_b))) {
      best = c.best;
    }
  }
  // Every pair at distance <= best < reach had |dx|, |dy| < reach: it was a candidate.
  if (!(best.distance < reach)) return std::nullopt;
  if (close_pairs != nullptr) {
    for (const Chunk& c : chunks_) close_pairs->insert(close_pairs->end(), c.close.begin(), c.close.end());
  }
  return best;
}

std::optional<ClosestPair> ClosestPairFinder::find(std::span<const NeighbourBody> bodies,
                                                   double collect_radius,
                                                   std::vector<std::pair<int, int>>* close_pairs,
                                                   WorkerPool* pool) {
  if (bodies.size() < 2) return std::nullopt;
  double reach = std::max(reach_ > 0.0 ? reach_ : spacing_guess(bodies), collect_radius);
  std::optional<ClosestPair> best;
  if (all_finite(bodies)) {
    positions_.clear();
    for (const NeighbourBody& b : bodies) positions_.push_back(b.p);
    for (int attempt = 0; attempt < 3 && !best && reach > 0.0 && std::isfinite(reach); ++attempt) {
      best = grid_pass(bodies, reach, collect_radius, close_pairs, pool);
      reach *= 4.0;
    }
  }
  if (!best) best = closest_pair(bodies, collect_radius, close_pairs);
  reach_ = best ? kReachMargin * best->distance : 0.0;
  return best;
}

RunMetrics::RunMetrics(const Scenario& scenario)
    : scenario_(scenario), config_(GuidanceConfig::from_scenario(scenario)), envelope_(scenario) {
  for (const UavSpec& u : scenario.uavs) {
    PerUav p;
    p.id = u.id;
    uavs_.push_back(p);
  }
  if (scenario.links) {
    links_.emplace(*scenario.links,
                   age_limit_ticks(scenario.params.row_age_limit, scenario.params.dt),
                   scenario.params.dt);
  }
}

// One UAV's record into its PerUav; status / failsafe changes go to `events`.
void RunMetrics::observe_uav(const UavTickRecord& r, PerUav& m, double t, bool final_tick,
                             Chunk& out) const {
  const ScenarioParams& params = scenario_.params;
  if (r.status != m.last_status) {
    out.events.push_back(
        {t, r.id, r.status == VehicleStatus::kActive ? "rejoined" : to_string(r.status)});
    m.last_status = r.status;
    out.status_event = true;
  }
  if (r.failsafe != m.last_failsafe) {
    out.events.push_back({t, r.id, r.failsafe ? "failsafe_entered" : "failsafe_left"});
    m.last_failsafe = r.failsafe;
  }
  if (r.status == VehicleStatus::kActive) {
    if (m.seen && r.target_index != m.last_target) ++m.switches;
    m.last_target = r.target_index;
    m.seen = true;
    const double err = (r.gamma.head<2>() - r.ref.head<2>()).norm();
    if (err < params.converge_tol) {
      if (!m.below_tol_since) m.below_tol_since = t;
    } else {
      m.below_tol_since.reset();
    }
    if (!final_tick) m.max_abs_u = std::max(m.max_abs_u, r.u.cwiseAbs().maxCoeff());
    out.active.push_back(NeighbourBody{r.id, body_position(r.x), r.gamma});
  } else {
    m.below_tol_since.reset();
  }
  m.last = r;
}

void RunMetrics::observe(const TickRecord& record, bool sample_costs, WorkerPool* pool) {
  const ScenarioParams& params = scenario_.params;
  const bool final_tick = record.k >= params.num_steps();
  const std::size_t n = std::min(record.uavs.size(), uavs_.size());
  chunks_.resize(static_cast<std::size_t>(pool != nullptr ? pool->size() : 1));
  last_.k = record.k;
  last_.t = record.t;
  last_.uavs.resize(record.uavs.size());
  for_chunks(pool, record.uavs.size(), [&](std::size_t begin, std::size_t end, int chunk) {
    Chunk& out = chunks_[static_cast<std::size_t>(chunk)];
    out.events.clear();
    out.active.clear();
    out.status_event = false;
    for (std::size_t i = begin; i < end; ++i) {
      if (i < n) observe_uav(record.uavs[i], uavs_[i], record.t, final_tick, out);
      last_.uavs[i] = record.uavs[i];
    }
  });
  // Chunks are contiguous and in order: concatenated, they are the sequential order.
  active_.clear();
  for (Chunk& c : chunks_) {
    events_.insert(events_.end(), c.events.begin(), c.events.end());
    status_event_ = status_event_ || c.status_event;
    active_.insert(active_.end(), c.active.begin(), c.active.end());
    c.events.clear();
    c.active.clear();
    c.status_event = false;
  }

  std::vector<std::pair<int, int>> close;
  if (const auto pair = closest_.find(active_, params.collision_radius, &close, pool)) {
    if (!min_pair_ || pair->distance < min_pair_->distance) {
      min_pair_ = pair;
      min_pair_t_ = record.t;
    }
  }
  for (const auto& pr : close) {
    const auto it = std::lower_bound(collision_pairs_.begin(), collision_pairs_.end(), pr);
    if (it == collision_pairs_.end() || *it != pr) {
      collision_first_t_.insert(collision_first_t_.begin() + (it - collision_pairs_.begin()),
                                record.t);
      collision_pairs_.insert(it, pr);
    }
  }
  if (sample_costs && !active_.empty()) sample_assignment_costs(record.t, pool);
  if (links_ && record.links) links_->observe(*record.links);
  if (envelope_.active()) observe_envelope(record, final_tick);
  ++ticks_;
}

// The greedy and the optimal assignment cost of this tick's table (active_): the two
// assignments run side by side when a pool has two threads.
void RunMetrics::sample_assignment_costs(double t, WorkerPool* pool) {
  const TargetField field = evaluate_targets(scenario_, t);
  table_.resize(active_.size());
  for_chunks(pool, active_.size(), [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t b = begin; b < end; ++b) {
      const NeighbourBody& body = active_[b];
      DistanceReport& row = table_[b];  // make_distance_report(), without reallocating
      row.uav_id = body.id;
      row.inside_area = field.area.contains(body.gamma.x(), body.gamma.y());
      row.distances.resize(field.targets.size());
      for (std::size_t j = 0; j < field.targets.size(); ++j) {
        row.distances[j] = footprint_distance(body.gamma, field.targets[j]);
      }
    }
  });
  double cost[2] = {0.0, 0.0};
  for_chunks(pool, 2, [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t which = begin; which < end; ++which) {
      const Assignment a = which == 0 ? assign_greedy(table_, config_.num_targets)
                                      : assign_optimal(table_, config_.num_targets);
      cost[which] = assignment_cost(table_, a);
    }
  }, 0);
  last_cost_greedy_ = cost[0];
  last_cost_optimal_ = cost[1];
  cost_greedy_sum_ += last_cost_greedy_;
  cost_optimal_sum_ += last_cost_optimal_;
  ++cost_samples_;
  have_cost_ = true;
}

void RunMetrics::observe_envelope(const TickRecord& record, bool final_tick) {
  envelope_samples_.resize(record.uavs.size());
  for (std::size_t i = 0; i < record.uavs.size(); ++i) {
    const UavTickRecord& r = record.uavs[i];
    envelope_samples_[i] = EnvelopeSample{r.id, r.status == VehicleStatus::kActive, r.x, r.u,
                                          (r.gamma.head<2>() - r.ref.head<2>()).norm(),
                                          r.target_index};
  }
  envelope_events_.clear();
  envelope_.observe(record.t, final_tick, envelope_samples_, envelope_events_);
  for (const EnvelopeEvent& e : envelope_events_) events_.push_back({e.t, e.uav_id, e.what});
}

bool RunMetrics::any_vehicle_fault() const { return status_event_; }

namespace {

int target_id(const Scenario& s, int index) {
  return index == kCentroid ? -1 : s.targets.at(static_cast<std::size_t>(index)).id;
}

nlohmann::json state_json(const StateVector& x) {
  return {{"rx", x[kRx]},       {"ry", x[kRy]}, {"theta", x[kTheta]}, {"v", x[kV]},
          {"omega", x[kOmega]}, {"rz", x[kRz]}, {"vz", x[kVz]}};
}

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json RunMetrics::summary() const {
  using nlohmann::json;
  json out;
  out["scenario"] = scenario_.name;
  out["status"] = any_vehicle_fault() ? "completed_with_faults" : "completed";
  out["dt"] = scenario_.params.dt;
  out["t_end"] = last_.t;
  out["ticks"] = ticks_;
  out["repulsion"] = std::string(to_string(scenario_.params.repulsion));
  out["psi_mode"] = std::string(to_string(scenario_.params.psi_mode));
  out["assignment"] = std::string(to_string(scenario_.params.assignment));

  json uavs = json::array();
  for (const PerUav& m : uavs_) {
    const UavTickRecord& r = m.last;
    json u;
    u["id"] = m.id;
    u["status"] = to_string(r.status);
    u["final_state"] = state_json(r.x);
    u["final_footprint"] = vec3(r.gamma);
    u["final_reference"] = vec3(r.ref);
    u["final_assignment"] = target_id(scenario_, r.target_index);
    u["final_error_xy"] = (r.gamma.head<2>() - r.ref.head<2>()).norm();
    u["assignment_switches"] = m.switches;
    u["convergence_time"] = m.below_tol_since ? json(*m.below_tol_since) : json(nullptr);
    u["max_abs_u"] = m.max_abs_u;
    uavs.push_back(u);
  }
  out["uavs"] = uavs;

  if (min_pair_) {
    out["min_pair_distance"] = {{"value", min_pair_->distance},
                                {"t", min_pair_t_},
                                {"pair", {min_pair_->id_a, min_pair_->id_b}}};
  } else {
    out["min_pair_distance"] = nullptr;
  }
  out["collision_radius"] = scenario_.params.collision_radius;
  out["collision"] = !collision_pairs_.empty();
  json pairs = json::array();
  for (std::size_t i = 0; i < collision_pairs_.size(); ++i) {
    pairs.push_back({{"pair", {collision_pairs_[i].first, collision_pairs_[i].second}},
                     {"first_t", collision_first_t_[i]}});
  }
  out["collision_pairs"] = pairs;

  // Footprint set of each target (and of the centroid, target -1) at the final tick: the
  // active UAVs whose final reference is that point, and how far their footprints are from it.
  const TargetField field = evaluate_targets(scenario_, last_.t);
  json spread = json::array();
  for (int index = kCentroid; index < static_cast<int>(field.targets.size()); ++index) {
    const Eigen::Vector2d point =
        index == kCentroid ? field.centroid.pos : field.targets[static_cast<std::size_t>(index)].pos;
    json ids = json::array();
    double max_d = 0.0, sum_d2 = 0.0;
    int count = 0;
    for (const UavTickRecord& r : last_.uavs) {
      if (r.status != VehicleStatus::kActive) continue;
      if ((r.ref.head<2>() - point).norm() > 1e-9) continue;
      const double d = (r.gamma.head<2>() - point).norm();
      ids.push_back(r.id);
      max_d = std::max(max_d, d);
      sum_d2 += d * d;
      ++count;
    }
    spread.push_back({{"target", target_id(scenario_, index)},
                      {"position", {point.x(), point.y()}},
                      {"uavs", ids},
                      {"max_distance", count ? json(max_d) : json(nullptr)},
                      {"rms_distance", count ? json(std::sqrt(sum_d2 / count)) : json(nullptr)}});
  }
  out["footprint_spread"] = spread;

  if (have_cost_) {
    out["assignment_cost"] = {
        {"samples", cost_samples_},
        {"greedy", {{"final", last_cost_greedy_}, {"mean", cost_greedy_sum_ / cost_samples_}}},
        {"optimal", {{"final", last_cost_optimal_}, {"mean", cost_optimal_sum_ / cost_samples_}}}};
  } else {
    out["assignment_cost"] = nullptr;
  }
  json events = json::array();
  for (const Event& e : events_) events.push_back({{"t", e.t}, {"uav", e.uav_id}, {"event", e.what}});
  out["events"] = events;
  if (links_) out["links"] = links_->summary();
  if (envelope_.active()) out["envelope"] = envelope_.summary();
  return out;
}

}  // namespace swarm
