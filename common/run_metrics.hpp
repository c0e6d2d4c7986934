#pragma once
// Run metrics: what summary.json reports, accumulated tick by tick from the same records
// in the in-process and the distributed paths.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "common/envelope_metrics.hpp"
#include "common/guidance.hpp"
#include "common/link_metrics.hpp"
#include "common/scenario.hpp"
#include "common/vehicle_state.hpp"
#include "common/worker_pool.hpp"

namespace swarm {

/// One UAV at one tick k: the state of tick k and the decision taken from it.
struct UavTickRecord {
  int id = 0;
  VehicleStatus status = VehicleStatus::kActive;
  StateVector x = StateVector::Zero();
  Eigen::Vector3d gamma = Eigen::Vector3d::Zero();  ///< footprint output Γ [m]
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();    ///< reference R [m]
  int target_index = kCentroid;                     ///< assignment (index; kCentroid = -1)
  InputVector u = InputVector::Zero();              ///< control held over [t_k, t_k+1)
  bool failsafe = false;  ///< the plant applies the safe law of MODEL.md §8 to this vehicle
};

/// Every UAV (sorted by id, inactive ones included) at tick k, t = k dt.
struct TickRecord {
  std::int64_t k = 0;
  double t = 0.0;
  std::vector<UavTickRecord> uavs;
  /// The agents' decisions under emulated links (scenario `links:`), else null.
  std::shared_ptr<const LinkTick> links = nullptr;
};

/// Closest pair of active bodies at one tick (ids ascending); none if < 2 active.
struct ClosestPair {
  double distance = 0.0;
  int id_a = 0, id_b = 0;
};

/// Exact closest pair among `bodies` (x-sorted sweep, O(N log N) typical). Pairs closer
/// than `collect_radius` are appended to `close_pairs` as (id_a, id_b), id_a < id_b.
/// Ties go to the lexicographically lower (id_a, id_b).
std::optional<ClosestPair> closest_pair(std::span<const NeighbourBody> bodies,
                                        double collect_radius,
                                        std::vector<std::pair<int, int>>* close_pairs);

/// closest_pair() on a uniform grid, for one swarm tick after tick: the same pair, distance
/// and close pairs (as a set; their order may differ), O(N) when the bodies are spread
/// roughly evenly. The grid reaches max(1.25 x the last result's distance, collect_radius) (a
/// guess from the bounding box at first); if nothing closer than that reach turns up it
/// widens the reach (x4, twice), then falls back to closest_pair() — always exact.
class ClosestPairFinder {
 public:
  /// With a `pool` the grid queries are split across its threads (same result).
  std::optional<ClosestPair> find(std::span<const NeighbourBody> bodies, double collect_radius,
                                  std::vector<std::pair<int, int>>* close_pairs,
                                  WorkerPool* pool = nullptr);

 private:
  struct Chunk {  // one pool chunk's candidates and findings
    std::vector<int> candidates;
    std::vector<std::pair<int, int>> close;
    ClosestPair best;
  };
  std::optional<ClosestPair> grid_pass(std::span<const NeighbourBody> bodies, double reach,
                                       double collect_radius,
                                       std::vector<std::pair<int, int>>* close_pairs,
                                       WorkerPool* pool);
  double reach_ = 0.0;  // [m] 0: unknown
  std::vector<Eigen::Vector3d> positions_;
  std::vector<Chunk> chunks_;
};

class RunMetrics {
 public:
  explicit RunMetrics(const Scenario& scenario);

  /// Feed every tick in order, k = 0, 1, ...; `sample_costs` also evaluates the greedy and
  /// the optimal assignment cost on this tick's table (costly for large swarms).
  /// With a `pool`, the per-UAV work is split across its threads; the metrics are identical
  /// for every pool size (combined in UAV order).
  void observe(const TickRecord& record, bool sample_costs, WorkerPool* pool = nullptr);

  /// The summary.json document. `status` is the run's outcome word.
  nlohmann::json summary() const;

  /// True when some vehicle ended faulted or lost at some point (failsafe events aside).
  bool any_vehicle_fault() const;

 private:
  struct PerUav {
    int id = 0;
    int switches = 0;
    int last_target = kCentroid;
    bool seen = false;
    std::optional<double> below_tol_since;
    double max_abs_u = 0.0;
    UavTickRecord last;
    VehicleStatus last_status = VehicleStatus::kActive;
    bool last_failsafe = false;
  };
  void observe_envelope(const TickRecord& record, bool final_tick);
  struct Event {
    double t;
    int uav_id;
    std::string what;
  };
  struct Chunk {  // one pool chunk's share of a tick, in UAV order
    std::vector<Event> events;
    std::vector<NeighbourBody> active;
    bool status_event = false;
  };
  void observe_uav(const UavTickRecord& r, PerUav& m, double t, bool final_tick, Chunk& out) const;
  void sample_assignment_costs(double t, WorkerPool* pool);
  const Scenario& scenario_;
  GuidanceConfig config_;
  std::vector<PerUav> uavs_;
  std::optional<ClosestPair> min_pair_;
  double min_pair_t_ = 0.0;
  std::vector<std::pair<int, int>> collision_pairs_;  // unique, sorted
  std::vector<double> collision_first_t_;
  std::vector<Event> events_;
  bool status_event_ = false;  // some event of events_ is a status change
  std::optional<LinkMetrics> links_;
  EnvelopeMetrics envelope_;  // limits and obstacles (MODEL.md §11-§12), when given
  std::vector<EnvelopeSample> envelope_samples_;
  std::vector<EnvelopeEvent> envelope_events_;
  TickRecord last_;
  std::int64_t ticks_ = 0;
  double cost_greedy_sum_ = 0.0, cost_optimal_sum_ = 0.0;
  std::int64_t cost_samples_ = 0;
  double last_cost_greedy_ = 0.0, last_cost_optimal_ = 0.0;
  bool have_cost_ = false;
  std::vector<Chunk> chunks_;
  std::vector<NeighbourBody> active_;  // this tick's active bodies, id order
  std::vector<DistanceReport> table_;  // this tick's distance table (cost samples)
  ClosestPairFinder closest_;
};

}  // namespace swarm
