#pragma once
// An independent check of summary.json: its metrics recomputed from the columns of
// trajectory.csv by plain brute force (all pairs at every tick, the optimal assignment by
// exhaustive search), sharing no code with common/run_metrics.* or allocator/. Only the target
// positions come from the library (common/target_motion, unit-tested on its own).
//
// Preconditions of the recomputation (trajectory.csv does not carry them, so they are the
// caller's promise): the run was recorded with every = 1 (every tick in the file — checked),
// and every UAV was active at every tick (no fault or loss: check summary "events" is empty).

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "common/scenario.hpp"

namespace swarm::testing {

/// One row of trajectory.csv (docs/outputs.md): state order rx, ry, theta, v, omega, rz, vz.
struct TrajectoryRow {
  double t = 0.0;
  int id = 0;
  std::array<double, 7> x{};
  double gamma_x = 0.0, gamma_y = 0.0;
  double ref_x = 0.0, ref_y = 0.0, ref_z = 0.0;
  int assigned = -1;  ///< target id, -1 = centroid
};

/// Reads trajectory.csv. Throws std::runtime_error if the header is not exactly the 15
/// columns of docs/outputs.md, or on anything read_csv() / strict number parsing rejects.
std::vector<TrajectoryRow> read_trajectory(const std::filesystem::path& csv);

/// The summary.json metrics that trajectory.csv determines (max_abs_u does not: u is not
/// recorded). Units as in docs/outputs.md "summary.json".
struct RecomputedMetrics {
  struct Uav {
    int id = 0;
    int final_assignment = -1;
    double final_error_xy = 0.0;             ///< [m] |Γxy - Rxy| at the last tick
    std::optional<double> convergence_time;  ///< first t from which the error stays < tol
    int assignment_switches = 0;
  };
  struct Pair {
    double value = 0.0;  ///< [m] body distance
    double t = 0.0;      ///< first tick at which it occurs
    int id_a = 0, id_b = 0;
  };
  struct Collision {
    int id_a = 0, id_b = 0;
    double first_t = 0.0;
  };
  struct Spread {
    int target = -1;  ///< target id, -1 = centroid
    double x = 0.0, y = 0.0;
    std::vector<int> uavs;  ///< ids whose final reference is this point
    std::optional<double> max_distance, rms_distance;
  };
  struct Cost {
    double greedy_final = 0.0, greedy_mean = 0.0, optimal_final = 0.0, optimal_mean = 0.0;
    long long samples = 0;
  };
  long long ticks = 0;
  double t_end = 0.0;
  std::vector<Uav> uavs;  ///< by id
  std::optional<Pair> min_pair;
  std::vector<Collision> collision_pairs;  ///< sorted by (id_a, id_b)
  std::vector<Spread> footprint_spread;    ///< centroid first, then targets by id
  std::optional<Cost> assignment_cost;
};

/// Recomputes the metrics of `scenario`'s run from its trajectory rows (preconditions
/// above). Greedy is the literal MODEL.md §5 rule (smallest distance among free pairs, ties to
/// the lower UAV id, then lower target id); the optimum is exhaustive over every assignment
/// of min(#inside D, #targets) pairs (dynamic programming over target subsets). Throws
/// std::invalid_argument if the rows do not hold ticks 0 .. num_steps with the same UAVs at
/// each, or if the scenario has more than 16 targets (the subset table's bound).
RecomputedMetrics recompute_metrics(const Scenario& scenario,
                                    const std::vector<TrajectoryRow>& rows);

/// Checks every row against the model, independently of the code that wrote it: the
/// footprint Γxy = (rx + c rz cos θ, ry + c rz sin θ) with c = cot φ; the reference
/// R = (position at t of the assigned target, or of the centroid for -1; the UAV's commanded
/// altitude); t = k dt at the k-th recorded tick (every = 1); ids as in the scenario. Numbers
/// with values_agree(tol). The failure lists the first 10 differences.
::testing::AssertionResult trajectory_consistent(const Scenario& scenario,
                                                 const std::vector<TrajectoryRow>& rows,
                                                 double tol);

/// Compares recomputed metrics with a summary.json document: ids, assignments, switches,
/// pairs, tick counts and times exactly; distances and costs with values_agree(tol). Every
/// difference is listed in the failure message.
::testing::AssertionResult metrics_match_summary(const RecomputedMetrics& metrics,
                                                 const nlohmann::json& summary, double tol);

}  // namespace swarm::testing
