#include "sim/plant.hpp"

#include <stdexcept>

#include "common/vehicle_step.hpp"

namespace swarm {

Plant::Plant(const Scenario& scenario)
    : params_{scenario.params.m, scenario.params.J},
      failsafe_(FailsafeParams::from_scenario(scenario.params)),
      failsafe_ticks_(failsafe_.timeout_ticks(scenario.params.dt)),
      dt_(scenario.params.dt),
      rz_min_(scenario.params.rz_min),
      limits_(uav_limits(scenario)) {
  vehicles_.reserve(scenario.uavs.size());
  for (const UavSpec& u : scenario.uavs) {
    PlantVehicle v;
    v.id = u.id;
    v.altitude_cmd = u.altitude_cmd;
    v.x = initial_state(u);
    vehicles_.push_back(v);
  }
}

void Plant::step(std::span<const InputVector> controls, WorkerPool* pool) {
  if (controls.size() != vehicles_.size()) {
    throw std::invalid_argument("Plant::step: one control per vehicle expected");
  }
  for_chunks(pool, vehicles_.size(), [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t i = begin; i < end; ++i) {
      PlantVehicle& v = vehicles_[i];
      if (v.status != VehicleStatus::kActive) continue;
      v.watch.resolve(controls[i], v.x, v.altitude_cmd, failsafe_, params_, failsafe_ticks_);
      advance(i, controls[i]);
    }
  });
  ++tick_;
}

void Plant::step(std::span<const std::optional<InputVector>> controls) {
  if (controls.size() != vehicles_.size()) {
    throw std::invalid_argument("Plant::step: one control slot per vehicle expected");
  }
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    PlantVehicle& v = vehicles_[i];
    if (v.status != VehicleStatus::kActive) continue;
    const InputVector u =
        v.watch.resolve(controls[i], v.x, v.altitude_cmd, failsafe_, params_, failsafe_ticks_);
    advance(i, u);
  }
  ++tick_;
}

InputVector Plant::control_for(std::size_t i, const std::optional<InputVector>& control) const {
  const PlantVehicle& v = vehicles_.at(i);
  ControlWatch watch = v.watch;  // a copy: the preview changes nothing
  return watch.resolve(control, v.x, v.altitude_cmd, failsafe_, params_, failsafe_ticks_);
}

void Plant::advance(std::size_t i, const InputVector& u) {
  PlantVehicle& v = vehicles_[i];
  const VehicleStepResult next = step_vehicle(v.x, u, dt_, params_, rz_min_, limits_[i]);
  v.applied_u = next.u;
  v.x = next.x;
  v.status = next.status;
}

}  // namespace swarm
