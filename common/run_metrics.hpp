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

class RunMetrics {
 public:
  explicit RunMetrics(const Scenario& scenario);

  /// Feed every tick in order, k = 0, 1, ...; `sample_costs` also evaluates the greedy and
  /// the optimal assignment cost on this tick's table (costly for large swarms).
  void observe(const TickRecord& record, bool sample_costs);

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
};

}  // namespace swarm
