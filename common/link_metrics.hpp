#pragma once
// What summary.json reports about emulated links (MODEL.md §10.4): row ages, decisions on
// incomplete tables, disagreement between agents, conflicts and when the assignment settled.
// Fed one LinkTick per tick by whichever path ran the agents' decisions.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "allocator/assignment.hpp"
#include "common/links.hpp"

namespace swarm {

/// One active UAV's decision at one tick.
struct LinkDecision {
  int uav_id = 0;
  Assignment assignment;       ///< on its own table: one entry per UAV in that table
  bool complete = true;        ///< its table held exactly the UAVs active at this tick
  std::int64_t rows_used = 0;  ///< rows of other UAVs in its table
  std::int64_t age_sum = 0;    ///< [ticks] sum of those rows' ages
  std::int64_t age_max = 0;    ///< [ticks] largest of them (0 if none)
};

/// Every active UAV's decision at tick k, and the assignment of the full table of tick k.
struct LinkTick {
  std::int64_t k = 0;
  double t = 0.0;
  std::vector<LinkDecision> decisions;  ///< sorted by uav id
  Assignment reference;                 ///< the allocator on every active UAV's current row
  int num_targets = 0;
};

/// Disagreement at one tick: two agents whose tables both hold UAV u give u different
/// targets (MODEL.md §10.4).
bool has_disagreement(const LinkTick& tick);

/// Conflicts at one tick among the targets the UAVs fly to (each UAV's own entry):
/// a target two or more UAVs fly to (shared), and a target nobody flies to although the
/// reference assigns it (unserved).
struct LinkConflicts {
  int shared = 0;
  int unserved = 0;
};
LinkConflicts find_conflicts(const LinkTick& tick);

/// Decisions and the ages of the other UAVs' rows they used (MODEL.md §9), summed over a run:
/// the part of the summary that the in-process `links:` path and the distributed realtime
/// path report alike.
struct TableAges {
  std::int64_t decisions = 0;
  std::int64_t incomplete = 0;  ///< decisions on a table without exactly the active UAVs
  std::int64_t rows = 0;        ///< rows of other UAVs used
  std::int64_t age_sum = 0;     ///< [ticks]
  std::int64_t age_max = 0;     ///< [ticks]

  /// One decision: its table complete or not, the rows of others it used, their age sum
  /// and largest age (>= 0).
  void add(bool complete, std::int64_t rows_used, std::int64_t ages, std::int64_t largest);
  /// Sets out["decisions"], out["incomplete_table_decisions"] and out["row_age"] =
  /// {rows, mean_ticks (null without rows), max_ticks}.
  void write(nlohmann::json& out) const;
};

class LinkMetrics {
 public:
  LinkMetrics(const LinkParams& params, std::int64_t age_limit, double dt);

  /// Feed every tick in order.
  void observe(const LinkTick& tick);

  /// The summary.json "links" object (docs/outputs.md).
  nlohmann::json summary() const;

 private:
  LinkParams params_;
  std::int64_t age_limit_;
  double dt_;
  std::int64_t ticks_ = 0;
  TableAges ages_;
  std::int64_t disagreement_ticks_ = 0, shared_ticks_ = 0, unserved_ticks_ = 0;
  std::int64_t conflict_ticks_ = 0, off_reference_ticks_ = 0;
  std::int64_t last_unsettled_k_ = -1;  // last tick with a disagreement or a conflict
  std::int64_t last_k_ = -1;
  std::map<int, std::vector<int>> final_tables_;  // by UAV: the ids of its last decision's table
};

}  // namespace swarm
