#pragma once
// In-process decision of a whole swarm at one tick: builds the distance table, runs the
// allocator once, culls neighbours with a uniform grid and calls compute_guidance() for
// every active vehicle — the same functions each distributed agent calls for itself.

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "common/guidance.hpp"
#include "common/neighbour_grid.hpp"
#include "common/run_metrics.hpp"
#include "common/worker_pool.hpp"
#include "sim/linked_tables.hpp"
#include "sim/plant.hpp"

namespace swarm {

class SwarmGuidance {
 public:
  explicit SwarmGuidance(const Scenario& scenario);

  /// Decides tick plant.tick() at t = plant.time(): fills `record` (every vehicle, sorted by
  /// id) and `controls` (index-aligned with plant.vehicles(); zero for inactive vehicles).
  /// A vehicle whose control cannot be computed gets u = 0 (the plant then faults it when
  /// it reaches the floor).
  /// With a `links:` section each vehicle decides on its own table (MODEL.md §10): its own
  /// current row and pose plus what the emulated links delivered, under the age rule; the
  /// record then carries a LinkTick. Without it, one assignment on the full table (§5).
  void decide(const Plant& plant, TickRecord& record, std::vector<InputVector>& controls);

  /// The first half of decide(): fills `record`'s k, t and every vehicle's id, status, x,
  /// gamma (u = 0; ref and target_index untouched) and returns the allocator's assignment of
  /// the active vehicles at t = plant.time() (valid until the next call). The distributed sim
  /// checks the agents' assignments against it.
  const Assignment& assign_active(const Plant& plant, TickRecord& record);

  /// Splits the per-vehicle work of decide() / assign_active() over `pool` (null: this
  /// thread only). The results are identical for every pool size (MODEL.md's operations per
  /// vehicle, in the same order; the assignment runs once, on this thread). The pool must
  /// outlive its use here.
  void set_pool(WorkerPool* pool) { pool_ = pool; }

  const GuidanceConfig& config() const { return config_; }
  /// The targets at the time of the last assign_active() / decide().
  const TargetField& field() const { return field_; }

 private:
  struct Scratch {  // one per pool chunk
    std::vector<int> candidates, kept;
    std::vector<NeighbourBody> neighbours;
  };
  void steer(const PlantVehicle& v, std::size_t i, int target, const TargetField& field,
             std::span<const NeighbourBody> neighbours, TickRecord& record,
             std::vector<InputVector>& controls) const;
  void fill_distance_report(const NeighbourBody& body, DistanceReport& row) const;
  void gather_neighbours(std::size_t b, Scratch& s) const;
  void decide_linked(const Plant& plant, TickRecord& record, std::vector<InputVector>& controls,
                     const TargetField& field, const Assignment& reference);

  const Scenario& scenario_;
  GuidanceConfig config_;
  double cutoff_;
  NeighbourGrid grid_;
  std::vector<NeighbourBody> bodies_;          // active vehicles, id order
  std::vector<std::size_t> body_vehicle_;      // body -> plant index
  std::vector<Eigen::Vector3d> positions_;
  std::vector<DistanceReport> table_;
  std::vector<NeighbourBody> neighbours_;       // decide_linked's
  std::vector<Scratch> scratch_;
  WorkerPool* pool_ = nullptr;
  TargetField field_;
  Assignment assignment_;
  std::optional<LinkedTables> links_;
  std::vector<Eigen::Vector3d> all_positions_;  // every vehicle, plant order
  std::vector<char> active_;                    // plant order
  std::vector<DistanceReport> view_;            // one receiver's table
};

}  // namespace swarm
