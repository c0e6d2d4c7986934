#pragma once
// In-process decision of a whole swarm at one tick: builds the distance table, runs the
// allocator once, culls neighbours with a uniform grid and calls compute_guidance() for
// every active vehicle — the same functions each distributed agent calls for itself.

#include <vector>

#include "common/guidance.hpp"
#include "common/neighbour_grid.hpp"
#include "common/run_metrics.hpp"
#include "sim/plant.hpp"

namespace swarm {

class SwarmGuidance {
 public:
  explicit SwarmGuidance(const Scenario& scenario);

  /// Decides tick plant.tick() at t = plant.time(): fills `record` (every vehicle, sorted by
  /// id) and `controls` (index-aligned with plant.vehicles(); zero for inactive vehicles).
  /// A vehicle whose control cannot be computed gets u = 0 (the plant then faults it when
  /// it reaches the floor).
  void decide(const Plant& plant, TickRecord& record, std::vector<InputVector>& controls);

  /// The first half of decide(): fills `record`'s k, t and every vehicle's id, status, x,
  /// gamma (u = 0; ref and target_index untouched) and returns the allocator's assignment of
  /// the active vehicles at t = plant.time() (valid until the next call). The distributed sim
  /// checks the agents' assignments against it.
  const Assignment& assign_active(const Plant& plant, TickRecord& record);

  const GuidanceConfig& config() const { return config_; }
  /// The targets at the time of the last assign_active() / decide().
  const TargetField& field() const { return field_; }

 private:
  const Scenario& scenario_;
  GuidanceConfig config_;
  double cutoff_;
  NeighbourGrid grid_;
  std::vector<NeighbourBody> bodies_;          // active vehicles, id order
  std::vector<std::size_t> body_vehicle_;      // body -> plant index
  std::vector<Eigen::Vector3d> positions_;
  std::vector<DistanceReport> table_;
  std::vector<int> candidates_;
  std::vector<NeighbourBody> neighbours_;
  TargetField field_;
  Assignment assignment_;
};

}  // namespace swarm
