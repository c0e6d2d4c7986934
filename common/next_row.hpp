#pragma once
// The distance-table row a UAV will have at the next tick, predicted from its own state and
// held control (MODEL.md §5.1): what a published row carries for the sparse-table rule of
// allocator/sparse_table.hpp.

#include <cstdint>
#include <optional>

#include "allocator/assignment.hpp"
#include "common/scenario.hpp"
#include "common/vehicle_state.hpp"

namespace swarm {

/// Row of UAV `uav_id` at tick k + 1, predicted at tick k from its state x (at t_k) and the
/// control u it holds over the step: x' = step_vehicle(x, u, dt, {m, J}, rz_min, limits) with
/// the UAV's own resolved limits (limits_of), then make_distance_report(uav_id, footprint of x', targets at t = (k + 1) dt).
/// nullopt if the step faults the vehicle (it then leaves the table at k + 1). Bit for bit
/// the row the plant's state gives at k + 1 when the plant steps the same x and u (lockstep).
/// Throws std::invalid_argument if the scenario's φ is out of range (the loader checks).
std::optional<DistanceReport> predict_next_row(int uav_id, const StateVector& x,
                                               const InputVector& u, const Scenario& scenario,
                                               std::int64_t k);

}  // namespace swarm
