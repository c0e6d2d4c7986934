#include "sim/swarm_guidance.hpp"

#include <algorithm>

namespace swarm {

SwarmGuidance::SwarmGuidance(const Scenario& scenario)
    : scenario_(scenario),
      config_(GuidanceConfig::from_scenario(scenario)),
      cutoff_(repulsion_cutoff(config_.repulsion)),
      grid_(std::max(cutoff_, 1.0)) {
  if (scenario.links) links_.emplace(scenario);
}

const Assignment& SwarmGuidance::assign_active(const Plant& plant, TickRecord& record) {
  const auto vehicles = plant.vehicles();
  record.k = plant.tick();
  record.t = plant.time();
  record.uavs.resize(vehicles.size());

  field_ = evaluate_targets(scenario_, record.t);
  for_chunks(pool_, vehicles.size(), [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t i = begin; i < end; ++i) {
      const PlantVehicle& v = vehicles[i];
      UavTickRecord& r = record.uavs[i];
      r.id = v.id;
      r.status = v.status;
      r.x = v.x;
      r.gamma = footprint_output(v.x, config_.sensor);
      r.u.setZero();
      r.failsafe = v.watch.failsafe;
      // Frozen vehicles keep the reference they last had in the record.
    }
  });
  bodies_.clear();
  body_vehicle_.clear();
  positions_.clear();
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    if (vehicles[i].status != VehicleStatus::kActive) continue;
    const UavTickRecord& r = record.uavs[i];
    bodies_.push_back(NeighbourBody{r.id, body_position(r.x), r.gamma});
    body_vehicle_.push_back(i);
    positions_.push_back(bodies_.back().p);
  }
  table_.resize(bodies_.size());
  for_chunks(pool_, bodies_.size(), [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t b = begin; b < end; ++b) fill_distance_report(bodies_[b], table_[b]);
  });
  assignment_ = assign(config_.assignment, table_, config_.num_targets);
  return assignment_;
}

// make_distance_report(body.id, body.gamma, field_), written into `row` (no allocation once
// the row has its size): the same operations in the same order.
void SwarmGuidance::fill_distance_report(const NeighbourBody& body, DistanceReport& row) const {
  row.uav_id = body.id;
  row.inside_area = field_.area.contains(body.gamma.x(), body.gamma.y());
  row.distances.resize(field_.targets.size());
  for (std::size_t j = 0; j < field_.targets.size(); ++j) {
    row.distances[j] = footprint_distance(body.gamma, field_.targets[j]);
  }
}

// Guidance of vehicle i (plant order) toward `target` among `neighbours`: its record and control.
void SwarmGuidance::steer(const PlantVehicle& v, std::size_t i, int target, const TargetField& field,
                          std::span<const NeighbourBody> neighbours, TickRecord& record,
                          std::vector<InputVector>& controls) const {
  const GuidanceResult g = compute_guidance(v.id, v.altitude_cmd, v.x, target, field, neighbours, config_);
  UavTickRecord& r = record.uavs[i];
  r.ref = g.ref.R;
  r.target_index = g.target_index;
  r.u = g.control.u;
  controls[i] = g.control.u;
}

void SwarmGuidance::decide(const Plant& plant, TickRecord& record,
                           std::vector<InputVector>& controls) {
  const auto vehicles = plant.vehicles();
  controls.assign(vehicles.size(), InputVector::Zero());
  const Assignment& assignment = assign_active(plant, record);
  const TargetField& field = field_;
  if (links_) {
    decide_linked(plant, record, controls, field, assignment);
    return;
  }
  const bool culling = cutoff_ > 0.0;
  if (culling) grid_.rebuild(positions_);
  scratch_.resize(static_cast<std::size_t>(pool_ != nullptr ? pool_->size() : 1));
  for_chunks(pool_, bodies_.size(), [&](std::size_t begin, std::size_t end, int chunk) {
    Scratch& s = scratch_[static_cast<std::size_t>(chunk)];
    for (std::size_t b = begin; b < end; ++b) {
      const std::size_t i = body_vehicle_[b];
      const PlantVehicle& v = vehicles[i];
      if (culling) gather_neighbours(b, s);
      // The assignment is sorted by uav id, as bodies_ is: entry b belongs to this vehicle.
      const int target = assignment.entries.at(b).uav_id == v.id ? assignment.entries[b].target_index
                                                                 : assignment.target_of(v.id);
      steer(v, i, target, field, culling ? s.neighbours : std::span<const NeighbourBody>{}, record,
            controls);
    }
  });
}

// The grid's candidates of body b that may be within the cut-off, in id order. The test keeps
// a superset of repulsion_force's own (d2 < cutoff^2, checked again there), so the force sums
// the same neighbours in the same order as with every grid candidate.
void SwarmGuidance::gather_neighbours(std::size_t b, Scratch& s) const {
  grid_.query_unsorted(bodies_[b].p, cutoff_, s.candidates);
  const double keep2 = cutoff_ * cutoff_ * (1.0 + 1e-9);
  s.kept.clear();
  for (int c : s.candidates) {
    if ((bodies_[b].p - bodies_[static_cast<std::size_t>(c)].p).squaredNorm() <= keep2) s.kept.push_back(c);
  }
  std::sort(s.kept.begin(), s.kept.end());
  s.neighbours.clear();
  for (int c : s.kept) s.neighbours.push_back(bodies_[static_cast<std::size_t>(c)]);
}

void SwarmGuidance::decide_linked(const Plant& plant, TickRecord& record,
                                  std::vector<InputVector>& controls, const TargetField& field,
                                  const Assignment& reference) {
  const auto vehicles = plant.vehicles();
  all_positions_.clear();
  active_.clear();
  for (const PlantVehicle& v : vehicles) {
    all_positions_.push_back(body_position(v.x));
    active_.push_back(v.status == VehicleStatus::kActive ? 1 : 0);
  }
  links_->exchange(record.k, all_positions_, active_, table_, bodies_, body_vehicle_);
  const std::int64_t age_limit = links_->age_limit();

  auto tick = std::make_shared<LinkTick>();
  tick->k = record.k;
  tick->t = record.t;
  tick->reference = reference;
  tick->num_targets = config_.num_targets;
  tick->decisions.reserve(bodies_.size());
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const std::size_t i = body_vehicle_[b];
    const PlantVehicle& v = vehicles[i];
    LinkDecision d;
    d.uav_id = v.id;
    // This UAV's table: its own current row, merged in id order with the usable rows.
    const TableCounts c = merge_table(
        record.k, age_limit, table_[b], links_->rows(i),
        [&](int id) { return active_[links_->index_of(id)] != 0; }, view_);
    d.rows_used = c.rows;
    d.age_sum = c.age_sum;
    d.age_max = c.age_max;
    const std::int64_t active_rows = 1 + c.active;
    d.complete = active_rows == static_cast<std::int64_t>(view_.size()) &&
                 active_rows == static_cast<std::int64_t>(bodies_.size());
    d.assignment = assign(config_.assignment, view_, config_.num_targets);
    const int target = d.assignment.target_of(v.id);

    neighbours_.clear();
    for (const auto& e : links_->poses(i).entries()) {
      if (usable(record.k, e.sent_tick, age_limit)) neighbours_.push_back(e.sample);
    }
    steer(v, i, target, field, neighbours_, record, controls);
    tick->decisions.push_back(std::move(d));
  }
  record.links = std::move(tick);
}

}  // namespace swarm
