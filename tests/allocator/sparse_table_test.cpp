// Unit tests of the sparse distance table (allocator/sparse_table.hpp, MODEL.md §5.1):
//  - lemma 1: assign_greedy on the relevant rows (or any superset) equals assign_greedy on
//    the full table, over many seeded random tables with heavy ties, outside rows with
//    garbage values, far targets, M = 0..6 and N = 0..200; relevant_rows against a
//    brute-force rank count;
//  - lemma 2: the publication rule never silences a relevant row when predictions are exact
//    (random multi-tick tables with leavers and joiners) or within the margin;
//  - the rule through the real in-process model (Plant + SwarmGuidance), where every tick
//    only the publishers' rows are used: the assignment equals the full greedy at every tick,
//    and the rows published per tick are counted (the figures of MODEL.md §5.1).

#include "allocator/sparse_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/footprint_output.hpp"
#include "common/guidance.hpp"
#include "common/next_row.hpp"
#include "common/rk4.hpp"
#include "common/scenario.hpp"
#include "common/target_motion.hpp"
#include "common/vehicle_step.hpp"
#include "sim/plant.hpp"
#include "sim/swarm_guidance.hpp"

namespace swarm {
namespace {

using Table = std::vector<DistanceReport>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr AssignmentMethod kGreedy = AssignmentMethod::kGreedy;

DistanceReport row(int id, bool inside, std::vector<double> d) {
  return DistanceReport{id, inside, std::move(d)};
}

std::vector<int> ids_of(const Table& t) {
  std::vector<int> ids;
  for (const DistanceReport& r : t) ids.push_back(r.uav_id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

Table rows_with_ids(const Table& t, const std::vector<int>& ids) {
  Table out;
  for (const DistanceReport& r : t)
    if (std::binary_search(ids.begin(), ids.end(), r.uav_id)) out.push_back(r);
  return out;
}

bool includes(const std::vector<int>& sup, const std::vector<int>& sub) {
  return std::includes(sup.begin(), sup.end(), sub.begin(), sub.end());
}

// Independent oracle of relevant_rows: an inside row is relevant iff, for some target,
// fewer than M inside rows have a smaller (distance, id) key.
std::vector<int> brute_relevant(const Table& t, int m) {
  std::vector<int> ids;
  for (const DistanceReport& a : t) {
    if (!a.inside_area) continue;
    for (int j = 0; j < m; ++j) {
      int before = 0;
      for (const DistanceReport& b : t) {
        if (!b.inside_area) continue;
        const double da = a.distances[j], db = b.distances[j];
        if (db < da || (db == da && b.uav_id < a.uav_id)) ++before;
      }
      if (before < m) {
        ids.push_back(a.uav_id);
        break;
      }
    }
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

// Rank (0-based) of UAV `id` for target j among the inside rows, by (distance, id).
int rank_of(const Table& t, int id, int j) {
  const auto it = std::find_if(t.begin(), t.end(), [&](const auto& r) { return r.uav_id == id; });
  int before = 0;
  for (const DistanceReport& b : t) {
    if (!b.inside_area) continue;
    const double da = it->distances[j], db = b.distances[j];
    if (db < da || (db == da && b.uav_id < id)) ++before;
  }
  return before;
}

// Random table: distinct shuffled ids; distances continuous, on a coarse grid (heavy ties),
// or rows copied from others (identical rows); one target possibly far outside everything;
// outside rows sometimes carry garbage (NaN, Inf, negative), which greedy ignores.
Table random_table(std::mt19937_64& rng, int n, int m) {
  std::uniform_int_distribution<int> kind_d(0, 3);
  const int kind = kind_d(rng);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double p_inside = std::vector<double>{1.0, 0.8, 0.5, 0.1}[kind_d(rng)];
  const bool far_target = u01(rng) < 0.3;
  std::vector<int> ids(static_cast<std::size_t>(n));
  std::set<int> used;
  std::uniform_int_distribution<int> id_d(-50, 3 * n + 50);
  for (int& id : ids) {
    do id = id_d(rng);
    while (!used.insert(id).second);
  }
  Table t;
  std::vector<std::vector<double>> clean;  // rows before any junk, to copy from
  for (int i = 0; i < n; ++i) {
    DistanceReport r;
    r.uav_id = ids[static_cast<std::size_t>(i)];
    r.inside_area = u01(rng) < p_inside;
    if (kind == 3 && i > 0 && u01(rng) < 0.6) {
      r.distances = clean[std::uniform_int_distribution<std::size_t>(0, clean.size() - 1)(rng)];
    } else {
      for (int j = 0; j < m; ++j) {
        double d = kind == 0 ? 100.0 * u01(rng) : std::floor(5.0 * u01(rng)) * 0.5;
        if (kind == 2) d = 1.0;
        if (far_target && j == m - 1) d += 1000.0;
        r.distances.push_back(d);
      }
    }
    clean.push_back(r.distances);
    if (!r.inside_area && m > 0 && u01(rng) < 0.3) {
      const double junk[] = {kNaN, kInf, -1.0};
      r.distances[0] = junk[std::uniform_int_distribution<int>(0, 2)(rng)];
    }
    t.push_back(std::move(r));
  }
  return t;
}

// --- lemma 1 ----------------------------------------------------------------------------

TEST(SparseTable, GreedyOnRelevantRowsEqualsFullTableOnRandomTables) {
  std::mt19937_64 rng(20261217);
  std::uniform_int_distribution<int> m_d(0, 6);
  const int sizes[] = {0, 1, 2, 3, 5, 6, 7, 12, 30, 60, 100, 200};
  int tables = 0;
  for (int rep = 0; rep < 60; ++rep) {
    for (int n : sizes) {
      const int m = m_d(rng);
      const Table full = random_table(rng, n, m);
      const std::vector<int> relevant = relevant_rows(full, m, kGreedy);
      ASSERT_EQ(relevant, brute_relevant(full, m)) << "n " << n << " m " << m;
      ASSERT_LE(relevant.size(), static_cast<std::size_t>(m * m));
      const Assignment expected = assign_greedy(full, m);
      // Lemma 1, directly: every assigned UAV is among the M nearest of its target.
      for (const auto& e : expected.entries) {
        if (e.target_index != kCentroid) {
          ASSERT_LT(rank_of(full, e.uav_id, e.target_index), m);
        }
      }
      const std::vector<int> roster = ids_of(full);
      const Assignment sparse =
          assign_greedy_published(rows_with_ids(full, relevant), roster, m);
      ASSERT_EQ(sparse.entries.size(), expected.entries.size());
      for (std::size_t k = 0; k < expected.entries.size(); ++k) {
        ASSERT_EQ(sparse.entries[k].uav_id, expected.entries[k].uav_id);
        ASSERT_EQ(sparse.entries[k].target_index, expected.entries[k].target_index)
            << "uav " << expected.entries[k].uav_id << " n " << n << " m " << m;
      }
      // Any superset of the relevant rows gives the same assignment too.
      std::vector<int> superset = relevant;
      for (int id : roster)
        if (std::uniform_int_distribution<int>(0, 2)(rng) == 0) superset.push_back(id);
      std::sort(superset.begin(), superset.end());
      superset.erase(std::unique(superset.begin(), superset.end()), superset.end());
      const Assignment wider = assign_greedy_published(rows_with_ids(full, superset), roster, m);
      for (const int id : roster) ASSERT_EQ(wider.target_of(id), expected.target_of(id));
      ++tables;
    }
  }
  EXPECT_EQ(tables, 60 * 12);
}

TEST(SparseTable, TheMthNearestCanBeNeededSoMCannotBeLowered) {
  // Targets A, B. UAV 1 is nearest to both and takes A (1.0 is the smallest pair); B then
  // goes to UAV 2, its 2nd nearest. UAV 3 is 3rd for both: irrelevant.
  const Table t = {row(1, true, {1.0, 2.0}), row(2, true, {3.0, 4.0}), row(3, true, {5.0, 6.0})};
  EXPECT_EQ(relevant_rows(t, 2, kGreedy), (std::vector<int>{1, 2}));
  const Assignment a = assign_greedy(t, 2);
  EXPECT_EQ(a.target_of(2), 1);
  EXPECT_EQ(rank_of(t, 2, 1), 1);  // the M-th (0-based M - 1) nearest of B
}

TEST(SparseTable, TiesRankByUavIdAsTheGreedyDoes) {
  // Every distance equal: the nearest M of each target are the M lowest ids.
  Table t;
  for (int id : {9, 4, 7, 1, 3}) t.push_back(row(id, true, {2.0, 2.0}));
  EXPECT_EQ(relevant_rows(t, 2, kGreedy), (std::vector<int>{1, 3}));
  const Assignment a = assign_greedy(t, 2);
  EXPECT_EQ(a.target_of(1), 0);
  EXPECT_EQ(a.target_of(3), 1);
}

TEST(SparseTable, EdgeCases) {
  EXPECT_TRUE(relevant_rows({}, 3, kGreedy).empty());
  // M = 0: nobody can get a target.
  EXPECT_TRUE(relevant_rows(Table{row(1, true, {})}, 0, kGreedy).empty());
  // M > N: every inside row is relevant; outside rows never are, whatever they hold.
  const Table t = {row(5, true, {1.0, 2.0, 3.0}), row(2, false, {kNaN, 0.0, 0.0}),
                   row(8, true, {0.5, 0.5, 0.5})};
  EXPECT_EQ(relevant_rows(t, 3, kGreedy), (std::vector<int>{5, 8}));
  // All outside.
  EXPECT_TRUE(relevant_rows(Table{row(1, false, {0.0}), row(2, false, {0.0})}, 1, kGreedy).empty());
}

TEST(SparseTable, RejectsWhatTheGreedyRejects) {
  EXPECT_THROW(relevant_rows(Table{row(1, true, {1.0}), row(1, true, {2.0})}, 1, kGreedy),
               std::invalid_argument);
  EXPECT_THROW(relevant_rows(Table{row(1, true, {1.0})}, 2, kGreedy), std::invalid_argument);
  EXPECT_THROW(relevant_rows(Table{row(1, true, {kNaN})}, 1, kGreedy), std::invalid_argument);
  EXPECT_THROW(relevant_rows(Table{row(1, true, {-1.0})}, 1, kGreedy), std::invalid_argument);
  EXPECT_THROW(relevant_rows(Table{}, -1, kGreedy), std::invalid_argument);
  EXPECT_THROW(relevant_rows(Table{}, 1, static_cast<AssignmentMethod>(7)), std::invalid_argument);
  EXPECT_THROW(
      assign_greedy_published(Table{row(1, true, {1.0})}, std::vector<int>{2, 3}, 1),
      std::invalid_argument);
  EXPECT_THROW(assign_greedy_published(Table{}, std::vector<int>{2, 2}, 1), std::invalid_argument);
}

TEST(SparseTable, OptimalFallsBackToTheFullTable) {
  const Table t = {row(1, true, {1.0}), row(2, true, {2.0}), row(3, false, {0.0})};
  EXPECT_EQ(relevant_rows(t, 1, AssignmentMethod::kOptimal), (std::vector<int>{1, 2, 3}));
  const PublicationRule rule(t, 1, AssignmentMethod::kOptimal);
  EXPECT_FALSE(rule.bounded());
  EXPECT_TRUE(rule.must_publish(row(9, true, {1e9})));
  EXPECT_TRUE(rule.must_publish(row(9, false, {1e9})));
}

// --- lemma 2: the publication rule ----------------------------------------------------------

TEST(SparsePublication, ThresholdIsTheMthPredictedKeyWithIdTieBreak) {
  // M = 2; predictions for target 0: (1.0, id 4), (2.0, id 6), (2.0, id 9); tau_0 = (2.0, 6).
  // Target 1 is far for everyone here, except where stated.
  const Table pred = {row(4, true, {1.0, 50.0}), row(9, true, {2.0, 50.0}),
                      row(6, true, {2.0, 50.0}), row(1, false, {0.0, 0.0})};
  const PublicationRule rule(pred, 2, kGreedy);
  EXPECT_TRUE(rule.bounded());
  EXPECT_TRUE(rule.must_publish(row(5, true, {2.0, 99.0})));   // (2.0, 5) < (2.0, 6)
  EXPECT_TRUE(rule.must_publish(row(6, true, {2.0, 99.0})));   // its own key: equal
  EXPECT_FALSE(rule.must_publish(row(7, true, {2.0, 99.0})));  // (2.0, 7) > (2.0, 6)
  EXPECT_FALSE(rule.must_publish(row(9, true, {2.0, 50.0})));  // 3rd for both targets
  EXPECT_TRUE(rule.must_publish(row(5, true, {9.0, 50.0})));   // (50, 5) < tau_1 = (50, 6)
  EXPECT_FALSE(rule.must_publish(row(7, true, {9.0, 50.0})));  // (50, 7) > tau_1
  EXPECT_FALSE(rule.must_publish(row(2, false, {0.0, 0.0})));  // outside D: centroid anyway
  EXPECT_TRUE(rule.must_publish(row(2, false, {9.0, 99.0}), /*joining=*/true));
  EXPECT_TRUE(rule.must_publish(row(7, true, {kNaN, 99.0})));  // malformed: let greedy see it
  EXPECT_THROW(rule.must_publish(row(7, true, {1.0})), std::invalid_argument);
}

TEST(SparsePublication, EveryInsideUavPublishesWhenFewerThanMWerePredicted) {
  const Table pred = {row(1, true, {1.0, 1.0, 1.0}), row(2, true, {1.0, 1.0, 1.0}),
                      row(3, false, {1.0, 1.0, 1.0})};
  const PublicationRule rule(pred, 3, kGreedy);
  EXPECT_FALSE(rule.bounded());
  EXPECT_TRUE(rule.must_publish(row(8, true, {1e6, 1e6, 1e6})));
  EXPECT_FALSE(rule.must_publish(row(8, false, {1e6, 1e6, 1e6})));
  const PublicationRule all = PublicationRule::publish_all(3, kGreedy);
  EXPECT_TRUE(all.must_publish(row(8, false, {1e6, 1e6, 1e6})));
  // M = 0: nobody needs to publish.
  EXPECT_FALSE(PublicationRule(Table{}, 0, kGreedy).must_publish(row(1, true, {})));
}

TEST(SparsePublication, RejectsBadPredictionsAndMargins) {
  EXPECT_THROW(PublicationRule(Table{row(1, true, {1.0}), row(1, true, {1.0})}, 1, kGreedy),
               std::invalid_argument);
  EXPECT_THROW(PublicationRule(Table{row(1, true, {kNaN})}, 1, kGreedy), std::invalid_argument);
  EXPECT_THROW(PublicationRule(Table{}, 1, kGreedy, -0.1), std::invalid_argument);
  EXPECT_THROW(PublicationRule(Table{}, 1, kGreedy, kNaN), std::invalid_argument);
  EXPECT_THROW(PublicationRule::publish_all(-1, kGreedy), std::invalid_argument);
  EXPECT_THROW(publishers(PublicationRule::publish_all(1, kGreedy),
                          Table{row(1, true, {1.0}), row(1, false, {1.0})}),
               std::invalid_argument);
}

TEST(SparsePublication, InexactPredictionsNeedTheMargin) {
  // M = 1. UAV 1 predicted 1.0 but truly at 1.2; UAV 2 truly at 1.1 is then the nearest.
  const Table pred = {row(1, true, {1.0})};
  const Table truth = {row(1, true, {1.2}), row(2, true, {1.1})};
  EXPECT_EQ(relevant_rows(truth, 1, kGreedy), (std::vector<int>{2}));
  EXPECT_FALSE(PublicationRule(pred, 1, kGreedy).must_publish(truth[1]));  // missed: unsafe
  EXPECT_TRUE(PublicationRule(pred, 1, kGreedy, 0.2).must_publish(truth[1]));
}

// One UAV of the random multi-tick table: quantized random walk of its distances (ties).
struct Walker {
  int id;
  bool inside;
  std::vector<double> d;
};

DistanceReport report(const Walker& w) { return DistanceReport{w.id, w.inside, w.d}; }

// Multi-tick tables where each UAV's next row is known exactly (lockstep), UAVs leave (they
// then predict nothing) and join (joining = true): every tick the publishers include the
// relevant rows, and greedy on the published rows equals greedy on the full table.
TEST(SparsePublication, ExactPredictionsNeverSilenceARelevantRow) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::int64_t silent_total = 0, rows_total = 0;
  for (int run = 0; run < 40; ++run) {
    const int m = 1 + run % 6;
    const int n0 = std::vector<int>{1, 5, 20, 60, 120}[static_cast<std::size_t>(run % 5)];
    int next_id = 1;
    std::vector<Walker> swarm;
    auto new_walker = [&] {
      Walker w{next_id++, u01(rng) < 0.8, {}};
      for (int j = 0; j < m; ++j) w.d.push_back(std::floor(40.0 * u01(rng)) * 0.5);
      return w;
    };
    for (int i = 0; i < n0; ++i) swarm.push_back(new_walker());
    PublicationRule rule = PublicationRule::publish_all(m, kGreedy);
    std::vector<int> joining;
    for (int tick = 0; tick < 60; ++tick) {
      Table full;
      for (const Walker& w : swarm) full.push_back(report(w));
      const std::vector<int> pub = publishers(rule, full, joining);
      ASSERT_TRUE(includes(pub, relevant_rows(full, m, kGreedy))) << "run " << run << " k " << tick;
      const Assignment expected = assign_greedy(full, m);
      const Assignment sparse = assign_greedy_published(rows_with_ids(full, pub), ids_of(full), m);
      ASSERT_EQ(sparse.entries.size(), expected.entries.size());
      for (std::size_t k = 0; k < expected.entries.size(); ++k)
        ASSERT_EQ(sparse.entries[k].target_index, expected.entries[k].target_index);
      silent_total += static_cast<std::int64_t>(full.size() - pub.size());
      rows_total += static_cast<std::int64_t>(full.size());
      // Advance: walk, flip inside now and then, leave, join.
      std::vector<Walker> next;
      for (Walker w : swarm) {
        if (u01(rng) < 0.02) continue;  // leaves: predicts nothing
        for (double& d : w.d) d = std::max(0.0, d + 0.5 * std::floor(3.0 * u01(rng) - 1.0));
        if (u01(rng) < 0.03) w.inside = !w.inside;
        next.push_back(w);
      }
      joining.clear();
      if (u01(rng) < 0.2) {
        next.push_back(new_walker());
        joining.push_back(next.back().id);
      }
      Table predicted;  // the publishers' predictions of their own next rows
      for (const Walker& w : next)
        if (std::binary_search(pub.begin(), pub.end(), w.id)) predicted.push_back(report(w));
      rule = PublicationRule(predicted, m, kGreedy);
      swarm = std::move(next);
    }
  }
  EXPECT_GT(silent_total, rows_total / 4);  // the rule does save rows
}

// Same with continuous distances known only to within delta (realtime): with margin delta
// the publishers still include the relevant rows of the true table.
TEST(SparsePublication, MarginCoversPredictionErrors) {
  std::mt19937_64 rng(34);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int run = 0; run < 30; ++run) {
    const int m = 1 + run % 6;
    const int n = 10 + 7 * run;
    const double delta = 0.05 + 0.5 * u01(rng);
    auto noisy = [&](const DistanceReport& r) {
      DistanceReport out = r;
      for (double& d : out.distances) d = std::max(0.0, d + delta * (2.0 * u01(rng) - 1.0));
      return out;
    };
    std::vector<Walker> swarm;
    for (int i = 0; i < n; ++i) {
      Walker w{i + 1, u01(rng) < 0.9, {}};
      for (int j = 0; j < m; ++j) w.d.push_back(100.0 * u01(rng));
      swarm.push_back(w);
    }
    PublicationRule rule = PublicationRule::publish_all(m, kGreedy);
    for (int tick = 0; tick < 40; ++tick) {
      Table truth, own;
      for (const Walker& w : swarm) {
        truth.push_back(report(w));
        own.push_back(noisy(truth.back()));  // what each UAV believes of itself
      }
      std::vector<int> pub;
      for (std::size_t i = 0; i < own.size(); ++i)
        if (rule.must_publish(own[i])) pub.push_back(own[i].uav_id);
      ASSERT_TRUE(includes(pub, relevant_rows(truth, m, kGreedy))) << "run " << run << " k " << tick;
      Table predicted;
      for (Walker& w : swarm) {
        for (double& d : w.d) d = std::max(0.0, d + 2.0 * (u01(rng) - 0.5));
        if (std::binary_search(pub.begin(), pub.end(), w.id)) predicted.push_back(noisy(report(w)));
      }
      rule = PublicationRule(predicted, m, kGreedy, delta);
    }
  }
}

// --- the agent's own prediction ----------------------------------------------------------------

TEST(SparsePrediction, StepVehicleIsRk4WithThePlantsFaultPolicy) {
  StateVector x;
  x << 0.0, 0.0, 0.0, 10.0, 0.0, 20.0, 0.0;
  const VehicleParams p{};
  const VehicleStepResult ok = step_vehicle(x, InputVector::Zero(), 0.01, p, 1.0);
  EXPECT_EQ(ok.status, VehicleStatus::kActive);
  EXPECT_EQ(ok.x, rk4_step(x, InputVector::Zero(), 0.01, p));
  const VehicleStepResult low = step_vehicle(x, InputVector::Zero(), 0.01, p, 20.0);
  EXPECT_EQ(low.status, VehicleStatus::kFaultMinAltitude);  // rz = 20 is not above 20
  EXPECT_EQ(low.x, ok.x);
  const VehicleStepResult diverged = step_vehicle(x, InputVector(1e300, 0.0, 0.0), 0.01, p, 1.0);
  EXPECT_EQ(diverged.status, VehicleStatus::kFaultDiverged);
  EXPECT_EQ(diverged.x, x);  // the last sound state is kept
  const Scenario s = load_scenario("paper_fig5");
  // u3 = -1e6 m/s^2 drops it ~50 m in one step: below the floor, it predicts no row.
  EXPECT_FALSE(predict_next_row(1, x, InputVector(0.0, 0.0, -1e6), s, 0).has_value());
  const std::optional<DistanceReport> r = predict_next_row(1, x, InputVector::Zero(), s, 0);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->distances.size(), s.targets.size());
}

// --- the rule through the in-process model ---------------------------------------------------

struct RowCounts {
  std::int64_t ticks = 0;
  std::int64_t published = 0, published_max = 0;
  std::int64_t relevant = 0, relevant_max = 0;
  std::int64_t full = 0;
  std::int64_t published_max_after_0 = 0;  // tick 0 publishes everything (no predictions yet)
  std::int64_t predicted_faults = 0;       // publishers that predicted their own fault
  std::int64_t peak_tick = 0;              // first tick > 0 with published_max_after_0 rows
  bool peak_unbounded = false;             // whether everyone inside had to publish there
};

// Runs the scenario as run_in_process does (Plant + SwarmGuidance, the full table), and
// alongside it the sparse protocol: at tick 0 everyone publishes; every publisher predicts
// its own next row with predict_next_row from its state and the control the model gave it;
// the next tick's rule is built from those predictions. Checks at every tick that the
// predictions were exact, that the publishers include the relevant rows, and that greedy on
// the published rows (silent UAVs at the centroid) gives every UAV the target the model did.
RowCounts run_sparse(const Scenario& s) {
  RowCounts c;
  const int m = static_cast<int>(s.targets.size());
  const AssignmentMethod method = s.params.assignment;
  const SensorGeometry sensor = SensorGeometry::from_phi_deg(s.params.phi_deg);
  Plant plant(s);
  SwarmGuidance guidance(s);
  TickRecord record;
  std::vector<InputVector> controls;
  PublicationRule rule = PublicationRule::publish_all(m, method);
  std::map<int, DistanceReport> predicted;  // by id, for tick k, made at k - 1
  const std::int64_t steps = s.params.num_steps();
  for (std::int64_t k = 0; k <= steps; ++k) {
    guidance.decide(plant, record, controls);
    const TargetField field = evaluate_targets(s, plant.time());
    Table full;
    for (const PlantVehicle& v : plant.vehicles())
      if (v.status == VehicleStatus::kActive)
        full.push_back(make_distance_report(v.id, footprint_output(v.x, sensor), field));
    for (const DistanceReport& r : full) {  // lockstep: each prediction is bit-exact
      const auto it = predicted.find(r.uav_id);
      if (it == predicted.end()) continue;
      EXPECT_EQ(it->second.inside_area, r.inside_area) << s.name << " k " << k;
      EXPECT_EQ(it->second.distances, r.distances) << s.name << " k " << k << " uav " << r.uav_id;
      predicted.erase(it);
    }
    EXPECT_TRUE(predicted.empty()) << s.name << " k " << k << ": a predicted UAV left";
    const std::vector<int> pub = publishers(rule, full);
    const std::vector<int> relevant = relevant_rows(full, m, method);
    EXPECT_TRUE(includes(pub, relevant)) << s.name << " k " << k;
    const std::vector<int> roster = ids_of(full);
    const Assignment expected = assign(method, full, m);
    Assignment sparse;
    if (method == kGreedy) {
      sparse = assign_greedy_published(rows_with_ids(full, pub), roster, m);
    } else {  // the fallback: everyone publishes, the full table is used
      EXPECT_EQ(pub, roster) << s.name << " k " << k;
      sparse = assign(method, rows_with_ids(full, pub), m);
    }
    EXPECT_EQ(sparse.entries.size(), expected.entries.size()) << s.name << " k " << k;
    if (sparse.entries.size() != expected.entries.size()) return c;
    for (std::size_t e = 0; e < expected.entries.size(); ++e)
      EXPECT_EQ(sparse.entries.at(e).target_index, expected.entries[e].target_index)
          << s.name << " k " << k;
    for (const UavTickRecord& u : record.uavs) {
      if (u.status == VehicleStatus::kActive) {
        EXPECT_EQ(sparse.target_of(u.id), u.target_index) << s.name << " k " << k << " uav " << u.id;
      }
    }
    ++c.ticks;
    c.published += static_cast<std::int64_t>(pub.size());
    c.published_max = std::max<std::int64_t>(c.published_max, static_cast<std::int64_t>(pub.size()));
    if (k > 0 && static_cast<std::int64_t>(pub.size()) > c.published_max_after_0) {
      c.published_max_after_0 = static_cast<std::int64_t>(pub.size());
      c.peak_tick = k;
      c.peak_unbounded = !rule.bounded();
    }
    c.relevant += static_cast<std::int64_t>(relevant.size());
    c.relevant_max = std::max<std::int64_t>(c.relevant_max, static_cast<std::int64_t>(relevant.size()));
    c.full += static_cast<std::int64_t>(full.size());
    if (k == steps) break;
    Table next_rows;
    const auto vehicles = plant.vehicles();
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      if (!std::binary_search(pub.begin(), pub.end(), vehicles[i].id)) continue;
      const std::optional<DistanceReport> next =
          predict_next_row(vehicles[i].id, vehicles[i].x, controls[i], s, k);
      if (!next) {  // will fault: leaves the table
        ++c.predicted_faults;
        continue;
      }
      next_rows.push_back(*next);
      predicted.emplace(next->uav_id, *next);
    }
    plant.step(controls);
    rule = PublicationRule(next_rows, m, method);
  }
  return c;
}

void report_counts(const Scenario& s, const RowCounts& c) {
  const double t = static_cast<double>(c.ticks);
  std::cout << "[sparse] " << ::testing::UnitTest::GetInstance()->current_test_info()->name()
            << " (" << s.name << "): N " << s.uavs.size() << ", M " << s.targets.size()
            << ", " << c.ticks << " ticks; rows published per tick mean "
            << static_cast<double>(c.published) / t << " max " << c.published_max
            << " (after tick 0: " << c.published_max_after_0 << " at tick " << c.peak_tick
            << (c.peak_unbounded ? ", rule unbounded" : "") << ")"
            << "; relevant mean " << static_cast<double>(c.relevant) / t << " max "
            << c.relevant_max << "; full table mean " << static_cast<double>(c.full) / t
            << "; predicted faults " << c.predicted_faults << "\n";
  ::testing::Test::RecordProperty("published_mean", std::to_string(static_cast<double>(c.published) / t));
  ::testing::Test::RecordProperty("published_max", std::to_string(c.published_max));
}

void check_scenario(const Scenario& s) {
  const RowCounts c = run_sparse(s);
  report_counts(s, c);
  const auto m = static_cast<std::int64_t>(s.targets.size());
  EXPECT_EQ(c.ticks, s.params.num_steps() + 1);
  if (s.params.assignment == kGreedy) {
    EXPECT_LE(c.relevant_max, m * m);
  }
}

std::string bench_scenario(const std::string& name) {
  return std::string(SWARM_BENCH_SCENARIO_DIR) + "/" + name + ".yaml";
}

TEST(SparseLockstep, Swarm24x4) { check_scenario(load_scenario("swarm_24x4")); }
TEST(SparseLockstep, MovingTargets) { check_scenario(load_scenario("moving_targets")); }
TEST(SparseLockstep, PaperFig5) { check_scenario(load_scenario("paper_fig5")); }
// D of 60 m x 60 m around the centroid: all four targets lie outside D.
TEST(SparseLockstep, Swarm24x4TargetsOutsideD) {
  check_scenario(load_scenario("swarm_24x4", {{"D.l", "60"}, {"D.w", "60"}, {"t_end", "20"}}));
}
// Optimal assignment: the rule falls back to every UAV publishing.
TEST(SparseLockstep, PaperFig5OptimalFallsBackToTheFullTable) {
  check_scenario(load_scenario("paper_fig5", {{"assignment", "optimal"}}));
}
TEST(SparseLockstep, Lattice30) { check_scenario(load_scenario(bench_scenario("lattice_30"))); }
TEST(SparseLockstep, Lattice60) { check_scenario(load_scenario(bench_scenario("lattice_60"))); }
TEST(SparseLockstep, Lattice100) { check_scenario(load_scenario(bench_scenario("lattice_100"))); }
// The lattices flown long enough to reach the targets and crowd them (and to fault some).
TEST(SparseLockstep, Lattice30Long) {
  check_scenario(load_scenario(bench_scenario("lattice_30"), {{"t_end", "40"}}));
}
TEST(SparseLockstep, Lattice60Long) {
  check_scenario(load_scenario(bench_scenario("lattice_60"), {{"t_end", "40"}}));
}
// A floor just under the flight altitude: the UAVs fault one after another, each predicting
// its own fault (and dropping out of the next tick's thresholds).
TEST(SparseLockstep, Swarm24x4WithFaults) {
  const Scenario s = load_scenario("swarm_24x4", {{"rz_min", "19.9"}, {"t_end", "20"}});
  const RowCounts c = run_sparse(s);
  report_counts(s, c);
  EXPECT_GT(c.predicted_faults, 0);
}
TEST(SparseLockstep, Lattice100Long) {
  check_scenario(load_scenario(bench_scenario("lattice_100"), {{"t_end", "40"}}));
}

}  // namespace
}  // namespace swarm
