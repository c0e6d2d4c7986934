#pragma once
// Task assignment of MODEL.md §5 on the table of per-UAV reports that agents publish.
//
// Targets are referred to by their index in the scenario's target list, which is sorted by
// increasing target id; so "lower target id" and "lower target index" are the same order.
// kCentroid (-1) means "no target: fly to the centroid C".

#include <span>
#include <string_view>
#include <vector>

namespace swarm {

inline constexpr int kCentroid = -1;

/// One row of the distance table: what UAV `uav_id` reports at a tick.
struct DistanceReport {
  int uav_id = 0;
  bool inside_area = false;       ///< footprint (Γx, Γy) inside the closed search area D
  std::vector<double> distances;  ///< [m] footprint-to-target xy distance, by target index
};

/// Result: one entry per reporting UAV, sorted by increasing uav_id.
struct Assignment {
  struct Entry {
    int uav_id = 0;
    int target_index = kCentroid;  ///< index into the id-sorted target list, or kCentroid
  };
  std::vector<Entry> entries;

  /// Target index of `uav_id`; kCentroid if it has none or is not in the table.
  /// O(log n): relies on `entries` being sorted by increasing uav_id, as assign_* return it.
  int target_of(int uav_id) const;
};

enum class AssignmentMethod { kGreedy, kOptimal };

/// Parses "greedy" / "optimal" (exact, case-sensitive); throws std::invalid_argument
/// otherwise, naming the rejected string.
AssignmentMethod parse_assignment_method(std::string_view name);
/// "greedy" / "optimal", the inverse of parse_assignment_method. Throws
/// std::invalid_argument for a value outside the enum.
std::string_view to_string(AssignmentMethod m);

/// Global greedy (MODEL.md §5): among UAVs inside D, repeatedly take the smallest distance
/// among still-unassigned (UAV, target) pairs; ties go to the lower UAV id, then the lower
/// target index; stop when targets or UAVs run out. UAVs outside D, and inside-D UAVs left
/// over, get kCentroid. The result does not depend on the order of the rows.
/// Throws std::invalid_argument on a malformed table: duplicate uav_id, a row whose
/// distances.size() != num_targets, or a non-finite / negative distance in an inside row
/// (the message names the uav_id and the problem; an outside row's distance values are
/// ignored, only its size is checked), or num_targets < 0.
///
/// Note: the key (distance, uav id, target index) gives the same result as (distance,
/// target index, uav id): within one distance class both are serial dictatorships that
/// yield the unique stable matching in which both sides prefer lower ids/indices. So only
/// "lower id beats higher id" and "lower index beats higher index" are observable.
///
/// Cost: rows are sorted by uav_id (skipped if already in order), then a scan with a cached
/// best target per UAV, O(n M) on typical tables (10,000 UAVs x 4 targets: about 1 ms,
/// measured); if the scan's work passes about n M log2(n M) (its O(rounds n M) worst case,
/// e.g. identical rows), the remaining rounds are finished by one sort of the free pairs and
/// a sweep. Either way the result is identical (tested).
Assignment assign_greedy(std::span<const DistanceReport> table, int num_targets);

/// Minimum total-distance assignment (Hungarian / min-cost matching) of
/// min(#inside, num_targets) pairs among UAVs inside D; the rest get kCentroid.
/// Deterministic and independent of row order (ties broken by uav id, then target index,
/// in the limited sense spelled out under "Tie behaviour" below).
/// Same errors as assign_greedy.
///
/// Algorithm: rectangular Hungarian (Jonker-Volgenant style shortest augmenting paths with
/// potentials) on the id-sorted table, rows = the smaller side; O(k^2 K), k = min(#inside, M),
/// K = max(#inside, M) — 10,000 UAVs x 4 targets is ~1e5 operations.
///
/// Tie behaviour, precisely: the result is a pure function of the table's contents (rows
/// are sorted by uav_id before anything else). Whenever the algorithm chooses between equal
/// candidates it takes the lowest uav id / target index, so the simplest ties resolve like
/// greedy's: a single target equidistant from several UAVs goes to the lowest id, and a
/// single UAV equidistant from several targets takes the lowest index. When several
/// different matchings share the minimum total, which one is returned is NOT guaranteed to
/// be the lexicographically smallest (nor greedy's): "equal total" would have to be decided
/// on rounded sums, so no exact lexicographic rule is attempted.
Assignment assign_optimal(std::span<const DistanceReport> table, int num_targets);

/// Dispatches on `method`; throws what the chosen method throws, and std::invalid_argument
/// for a value outside the enum.
Assignment assign(AssignmentMethod method, std::span<const DistanceReport> table,
                  int num_targets);

/// Total footprint-to-target distance [m] of the assigned (non-centroid) pairs, summed in
/// the order of assignment.entries (so the result is reproducible bit for bit).
/// Throws std::invalid_argument if the table has a duplicate uav_id, or an assigned entry's
/// uav_id is not in the table, or its target index is outside that row's distances.
double assignment_cost(std::span<const DistanceReport> table, const Assignment& assignment);

}  // namespace swarm
