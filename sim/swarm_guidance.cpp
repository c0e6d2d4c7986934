#include "sim/swarm_guidance.hpp"

#include <algorithm>

namespace swarm {

SwarmGuidance::SwarmGuidance(const Scenario& scenario)
    : scenario_(scenario),
      config_(GuidanceConfig::from_scenario(scenario)),
      cutoff_(repulsion_cutoff(config_.repulsion)),
      grid_(std::max(cutoff_, 1.0)) {}

const Assignment& SwarmGuidance::assign_active(const Plant& plant, TickRecord& record) {
  const auto vehicles = plant.vehicles();
  record.k = plant.tick();
  record.t = plant.time();
  record.uavs.resize(vehicles.size());

  field_ = evaluate_targets(scenario_, record.t);
  bodies_.clear();
  body_vehicle_.clear();
  positions_.clear();
  table_.clear();
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const PlantVehicle& v = vehicles[i];
    UavTickRecord& r = record.uavs[i];
    r.id = v.id;
    r.status = v.status;
    r.x = v.x;
    r.gamma = footprint_output(v.x, config_.sensor);
    r.u.setZero();
    if (v.status != VehicleStatus::kActive) {
      // Frozen vehicles keep the reference they last had in the record.
      continue;
    }
    bodies_.push_back(NeighbourBody{v.id, body_position(v.x), r.gamma});
    body_vehicle_.push_back(i);
    positions_.push_back(bodies_.back().p);
    table_.push_back(make_distance_report(v.id, r.gamma, field_));
  }
  assignment_ = assign(config_.assignment, table_, config_.num_targets);
  return assignment_;
}

void SwarmGuidance::decide(const Plant& plant, TickRecord& record,
                           std::vector<InputVector>& controls) {
  const auto vehicles = plant.vehicles();
  controls.assign(vehicles.size(), InputVector::Zero());
  const Assignment& assignment = assign_active(plant, record);
  const TargetField& field = field_;
  const bool culling = cutoff_ > 0.0;
  if (culling) grid_.rebuild(positions_);

  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const std::size_t i = body_vehicle_[b];
    const PlantVehicle& v = vehicles[i];
    neighbours_.clear();
    if (culling) {
      grid_.query(bodies_[b].p, cutoff_, candidates_);
      for (int c : candidates_) neighbours_.push_back(bodies_[static_cast<std::size_t>(c)]);
    }
    // The assignment is sorted by uav id, as bodies_ is: entry b belongs to this vehicle.
    const int target = assignment.entries.at(b).uav_id == v.id ? assignment.entries[b].target_index
                                                               : assignment.target_of(v.id);
    const GuidanceResult g =
        compute_guidance(v.id, v.altitude_cmd, v.x, target, field, neighbours_, config_);
    UavTickRecord& r = record.uavs[i];
    r.ref = g.ref.R;
    r.target_index = g.target_index;
    r.u = g.control.u;
    controls[i] = g.control.u;
  }
}

}  // namespace swarm
