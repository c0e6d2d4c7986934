#pragma once
// The sparse distance table of MODEL.md §5.1: the global greedy needs only the rows of the
// UAVs that are among the M nearest of some target, and in lockstep a UAV can tell from the
// previous tick's published predictions whether it may be one of them.
//
// Order used throughout: for target j, the inside-D rows are ranked by the key
// (distances[j], uav_id) — assign_greedy's order (distance, then lower id first). M is
// num_targets. Outside-D rows never rank (assign_greedy sends them to the centroid).
//
// Everything here is exact for AssignmentMethod::kGreedy only. For kOptimal (Hungarian) the
// functions fall back to the full table: every row is relevant and every UAV publishes.

#include <span>
#include <vector>

#include "allocator/assignment.hpp"

namespace swarm {

/// Ids (increasing) of the rows that assign_greedy can give a target: the union over
/// targets j of the M inside-D rows smallest by (distances[j], uav_id); fewer than M inside
/// rows means all of them. For kOptimal: every row's id. At most M² ids (greedy).
/// assign_greedy on any subset of `table` that contains these rows gives every UAV the
/// target it gets from the full table (MODEL.md §5.1, lemma 1; tested).
/// Throws std::invalid_argument on the tables assign_greedy rejects (duplicate uav_id,
/// distances.size() != num_targets, a non-finite or negative distance in an inside row,
/// num_targets < 0) and for an AssignmentMethod outside the enum.
std::vector<int> relevant_rows(std::span<const DistanceReport> table, int num_targets,
                               AssignmentMethod method);

/// assign_greedy on the published rows, with one entry per id in `roster` (the UAVs that
/// are in the full table this tick, any order): a roster UAV without a published row gets
/// kCentroid. Entries sorted by uav_id, so when `published` holds the relevant rows of the
/// full table the result equals assign_greedy(full table) entry for entry.
/// Throws what assign_greedy throws on `published`, and std::invalid_argument if `roster`
/// has a duplicate or lacks a published uav_id.
Assignment assign_greedy_published(std::span<const DistanceReport> published,
                                   std::span<const int> roster, int num_targets);

/// Publication rule for tick k+1 (MODEL.md §5.1, lemma 2), built from the predictions that
/// the rows published at tick k carried: each is that UAV's own row at tick k+1.
///
/// A UAV with own tick-(k+1) row r must publish iff
///   - the rule is publish_all() (tick 0, previous tick unknown), or it is joining/rejoining;
///   - or r is inside D and either fewer than M of the predicted rows are inside D, or for
///     some target j (r.distances[j], r.uav_id) <= tau_j, the M-th smallest (distance,
///     uav_id) key of the predicted inside rows for j (margin 0); with a margin delta > 0,
///     the test is r.distances[j] <= tau_j.distance + 2 delta;
///   - or r is malformed (a non-finite or negative inside distance): publishing it makes the
///     published table fail exactly as the full one would.
/// Otherwise it stays silent, and it is then not a relevant row of tick k+1 — provided that
/// (exact lockstep) every prediction equals the row that UAV really has at k+1 and every
/// predicted UAV is still in the table at k+1 (the caller drops the predictions of UAVs it
/// knows have left; a UAV that will fault predicts nothing). With a margin delta, the
/// requirement is |true - used| <= delta for every distance, own and predicted, and a
/// prediction marked inside D must really be inside.
class PublicationRule {
 public:
  /// Every UAV publishes (first tick, or the previous tick's publications are unknown).
  static PublicationRule publish_all(int num_targets, AssignmentMethod method);

  /// `predicted`: the tick-(k+1) rows predicted by the tick-k publishers (any order).
  /// `margin` [m] >= 0: 0 in lockstep. kOptimal gives a rule under which every UAV publishes.
  /// Throws std::invalid_argument on the tables assign_greedy rejects, a negative or
  /// non-finite margin, or an AssignmentMethod outside the enum.
  PublicationRule(std::span<const DistanceReport> predicted, int num_targets,
                  AssignmentMethod method, double margin = 0.0);

  /// Whether the UAV whose own tick-(k+1) row is `own` publishes it (see the class comment).
  /// Throws std::invalid_argument if own.distances.size() != num_targets.
  bool must_publish(const DistanceReport& own, bool joining = false) const;

  /// False when every inside UAV publishes: publish_all(), kOptimal, or fewer than M
  /// predicted inside rows.
  bool bounded() const { return bounded_; }

  int num_targets() const { return num_targets_; }

 private:
  struct Key {
    double distance = 0.0;
    int uav_id = 0;
  };
  PublicationRule(int num_targets, bool publish_everyone);

  int num_targets_ = 0;
  bool publish_everyone_ = true;  // publish_all() or kOptimal
  bool bounded_ = false;
  double margin_ = 0.0;
  std::vector<Key> tau_;  // by target index, when bounded_
};

/// Ids (increasing) of the rows of `table` (tick k+1, the full table) that publish under
/// `rule` — what every agent decides for itself, computed centrally (by a sim that holds
/// every state, or a test). `joining`: ids that are joining or rejoining at this tick.
/// Throws what PublicationRule::must_publish throws, and std::invalid_argument on a duplicate
/// uav_id in `table`.
std::vector<int> publishers(const PublicationRule& rule, std::span<const DistanceReport> table,
                            std::span<const int> joining = {});

}  // namespace swarm
