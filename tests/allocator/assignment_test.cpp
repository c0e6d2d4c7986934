// Unit tests of the task assignment (MODEL.md §5): global greedy with ties to the lower UAV
// id then the lower target index, the optimal (min total distance) alternative, validation,
// and the helpers. Expected answers are worked out by hand in the comments or come from
// independent oracles written here (a literal greedy and a brute-force optimum).

#include "allocator/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "allocator/assignment_internal.hpp"

namespace swarm {
namespace {

using Table = std::vector<DistanceReport>;
using Pairs = std::vector<std::pair<int, int>>;  // (uav_id, target_index), by uav_id

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

DistanceReport row(int id, bool inside, std::initializer_list<double> d) {
  return DistanceReport{id, inside, std::vector<double>(d)};
}

Pairs pairs_of(const Assignment& a) {
  Pairs p;
  for (const auto& e : a.entries) p.emplace_back(e.uav_id, e.target_index);
  return p;
}

// Scan budget that lets the scan fill its caches (n·M steps for n inside UAVs) plus `extra`
// steps, so that it hands over to the sort part-way through the rounds.
std::size_t budget_after_fill(std::span<const DistanceReport> t, int m, std::size_t extra) {
  const auto inside = static_cast<std::size_t>(
      std::count_if(t.begin(), t.end(), [](const auto& r) { return r.inside_area; }));
  return inside * static_cast<std::size_t>(std::max(m, 0)) + extra;
}

Assignment handover(std::span<const DistanceReport> t, int m, std::size_t extra) {
  return internal::assign_greedy_with_budget(t, m, budget_after_fill(t, m, extra));
}

// Every way the library computes a greedy answer: the public entry points, the pure scan,
// the pure sort, and scans that hand over to the sort after 0, a few, or more rounds.
using AssignFn = std::function<Assignment(std::span<const DistanceReport>, int)>;
const std::vector<std::pair<std::string, AssignFn>>& greedy_variants() {
  using Span = std::span<const DistanceReport>;
  static const std::vector<std::pair<std::string, AssignFn>> v = {
      {"assign_greedy", assign_greedy},
      {"assign(kGreedy)", [](Span t, int m) { return assign(AssignmentMethod::kGreedy, t, m); }},
      {"scan", internal::assign_greedy_scan},
      {"sort", internal::assign_greedy_sort},
      {"handover+0", [](Span t, int m) { return handover(t, m, 0); }},
      {"handover+7", [](Span t, int m) { return handover(t, m, 7); }},
      {"handover+60", [](Span t, int m) { return handover(t, m, 60); }},
  };
  return v;
}

void expect_greedy(const Table& t, int m, const Pairs& expected) {
  for (const auto& [name, fn] : greedy_variants()) EXPECT_EQ(pairs_of(fn(t, m)), expected) << name;
}

// --- Independent oracles --------------------------------------------------------------------

// MODEL.md §5 read literally: every round, scan ALL free (inside UAV, target) pairs in the
// given (unsorted) row order and keep the smallest by the explicit key
// (distance, uav_id, target index). Quadratic per round, obviously correct.
Pairs reference_greedy(const Table& t, int m) {
  std::vector<std::size_t> order(t.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return t[a].uav_id < t[b].uav_id; });
  std::vector<int> target(t.size(), kCentroid);
  std::vector<bool> taken(static_cast<std::size_t>(m), false);
  for (;;) {
    bool found = false;
    double bd = 0;
    int bid = 0, bt = 0;
    std::size_t brow = 0;
    for (std::size_t r = 0; r < t.size(); ++r) {
      if (!t[r].inside_area || target[r] != kCentroid) continue;
      for (int k = 0; k < m; ++k) {
        if (taken[static_cast<std::size_t>(k)]) continue;
        const double d = t[r].distances[static_cast<std::size_t>(k)];
        const bool better = !found || d < bd || (d == bd && t[r].uav_id < bid) ||
                            (d == bd && t[r].uav_id == bid && k < bt);
        if (better) {
          found = true;
          bd = d;
          bid = t[r].uav_id;
          bt = k;
          brow = r;
        }
      }
    }
    if (!found) break;
    target[brow] = bt;
    taken[static_cast<std::size_t>(bt)] = true;
  }
  Pairs p;
  for (std::size_t r : order) p.emplace_back(t[r].uav_id, target[r]);
  return p;
}

// Minimum total distance over every assignment of exactly min(#inside, m) pairs, by
// exhaustive recursion (each inside UAV takes a free target or none).
double brute_force_optimum(const Table& t, int m) {
  std::vector<const DistanceReport*> in;
  for (const auto& r : t)
    if (r.inside_area) in.push_back(&r);
  const std::size_t k = std::min(in.size(), static_cast<std::size_t>(m));
  std::vector<bool> taken(static_cast<std::size_t>(m), false);
  double best = kInf;
  std::function<void(std::size_t, std::size_t, double)> rec = [&](std::size_t i, std::size_t used,
                                                                  double cost) {
    if (used == k) {
      best = std::min(best, cost);
      return;
    }
    if (in.size() - i < k - used) return;  // not enough UAVs left to reach k pairs
    rec(i + 1, used, cost);                // UAV i gets no target
    for (int j = 0; j < m; ++j) {
      if (taken[static_cast<std::size_t>(j)]) continue;
      taken[static_cast<std::size_t>(j)] = true;
      rec(i + 1, used + 1, cost + in[i]->distances[static_cast<std::size_t>(j)]);
      taken[static_cast<std::size_t>(j)] = false;
    }
  };
  rec(0, 0, 0.0);
  return best;
}

// Structural checks every assignment must pass: one entry per row, sorted by id; targets
// only for inside UAVs; no target used twice; exactly min(#inside, m) pairs.
void expect_well_formed(const Table& t, int m, const Assignment& a) {
  std::vector<int> ids;
  for (const auto& r : t) ids.push_back(r.uav_id);
  std::sort(ids.begin(), ids.end());
  ASSERT_EQ(a.entries.size(), ids.size());
  std::vector<bool> used(static_cast<std::size_t>(m), false);
  std::size_t inside = 0, assigned = 0;
  for (const auto& r : t) inside += r.inside_area ? 1 : 0;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const auto& e = a.entries[k];
    ASSERT_EQ(e.uav_id, ids[k]);
    if (e.target_index == kCentroid) continue;
    ASSERT_GE(e.target_index, 0);
    ASSERT_LT(e.target_index, m);
    ASSERT_FALSE(used[static_cast<std::size_t>(e.target_index)]) << "target used twice";
    used[static_cast<std::size_t>(e.target_index)] = true;
    const auto it =
        std::find_if(t.begin(), t.end(), [&](const auto& r) { return r.uav_id == e.uav_id; });
    ASSERT_TRUE(it->inside_area) << "outside UAV " << e.uav_id << " got a target";
    ++assigned;
  }
  EXPECT_EQ(assigned, std::min(inside, static_cast<std::size_t>(m)));
}

// Random table: distinct (possibly negative) ids in random row order; each UAV inside with
// probability p_inside; integer distances in [0, max_int] when max_int > 0 (many exact ties),
// else uniform reals in [0, 100). Outside rows carry garbage (NaN, negative) on purpose: it
// must be ignored.
Table random_table(std::mt19937_64& rng, int n, int m, double p_inside, int max_int) {
  std::vector<int> ids(static_cast<std::size_t>(3 * n + 10));
  std::iota(ids.begin(), ids.end(), -n);
  std::shuffle(ids.begin(), ids.end(), rng);
  std::bernoulli_distribution inside(p_inside), garbage(0.3);
  std::uniform_int_distribution<int> di(0, std::max(max_int, 0));
  std::uniform_real_distribution<double> dr(0.0, 100.0);
  Table t;
  for (int k = 0; k < n; ++k) {
    DistanceReport r;
    r.uav_id = ids[static_cast<std::size_t>(k)];
    r.inside_area = inside(rng);
    for (int j = 0; j < m; ++j) {
      double d = max_int > 0 ? di(rng) : dr(rng);
      if (!r.inside_area && garbage(rng)) d = (j % 2 == 0) ? kNaN : -1.0;
      r.distances.push_back(d);
    }
    t.push_back(std::move(r));
  }
  return t;
}

template <class F>
void expect_invalid(F&& f, std::initializer_list<const char*> needles) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const char* n : needles)
      EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
  }
}

// --- Method names and small helpers ---------------------------------------------------------

TEST(AssignmentMethod, ParseAndToStringRoundTrip) {
  EXPECT_EQ(parse_assignment_method("greedy"), AssignmentMethod::kGreedy);
  EXPECT_EQ(parse_assignment_method("optimal"), AssignmentMethod::kOptimal);
  EXPECT_EQ(to_string(AssignmentMethod::kGreedy), "greedy");
  EXPECT_EQ(to_string(AssignmentMethod::kOptimal), "optimal");
  for (auto m : {AssignmentMethod::kGreedy, AssignmentMethod::kOptimal})
    EXPECT_EQ(parse_assignment_method(to_string(m)), m);
}

TEST(AssignmentMethod, UnknownNamesThrowAndNameTheInput) {
  expect_invalid([] { parse_assignment_method("hungarian"); }, {"hungarian"});
  expect_invalid([] { parse_assignment_method("Greedy"); }, {"Greedy"});
  expect_invalid([] { parse_assignment_method(""); }, {"greedy", "optimal"});
  expect_invalid([] { (void)to_string(static_cast<AssignmentMethod>(42)); }, {"42"});
}

TEST(Assignment, TargetOf) {
  Assignment a;
  a.entries = {{-3, 2}, {1, kCentroid}, {4, 0}, {9, 1}};
  EXPECT_EQ(a.target_of(-3), 2);
  EXPECT_EQ(a.target_of(4), 0);
  EXPECT_EQ(a.target_of(9), 1);
  EXPECT_EQ(a.target_of(1), kCentroid);    // in the table, no target
  EXPECT_EQ(a.target_of(5), kCentroid);    // not in the table (between ids)
  EXPECT_EQ(a.target_of(100), kCentroid);  // not in the table (past the end)
  EXPECT_EQ(a.target_of(-10), kCentroid);  // not in the table (before the start)
  EXPECT_EQ(Assignment{}.target_of(0), kCentroid);
}

TEST(Assignment, EmptyTableAndZeroTargets) {
  const Table empty;
  EXPECT_TRUE(assign_greedy(empty, 3).entries.empty());
  EXPECT_TRUE(assign_optimal(empty, 3).entries.empty());
  // No targets: every UAV, inside or not, flies to the centroid.
  const Table t = {row(2, true, {}), row(1, false, {})};
  expect_greedy(t, 0, {{1, kCentroid}, {2, kCentroid}});
  EXPECT_EQ(pairs_of(assign_optimal(t, 0)), (Pairs{{1, kCentroid}, {2, kCentroid}}));
}

// --- Hand-worked greedy tables ----------------------------------------------------------------

TEST(AssignGreedy, MoreUavsThanTargetsHandWorked) {
  //            t0  t1
  //   uav 1:    5   1
  //   uav 2:    2   3
  //   uav 3:    4   6
  // Round 1: smallest of all six is 1 (uav 1, t1): assign, drop uav 1 and t1.
  // Round 2: left are (2,t0)=2 and (3,t0)=4: uav 2 takes t0. Targets run out.
  // uav 3 is inside D but left over: centroid.
  const Table t = {row(3, true, {4, 6}), row(1, true, {5, 1}), row(2, true, {2, 3})};
  expect_greedy(t, 2, {{1, 1}, {2, 0}, {3, kCentroid}});
  EXPECT_EQ(assignment_cost(t, assign_greedy(t, 2)), 3.0);
}

TEST(AssignGreedy, MoreTargetsThanUavsHandWorked) {
  //            t0  t1  t2  t3
  //   uav 10:   8   3   6   9
  //   uav 20:   4   2   7   1
  // Round 1: global min 1 = (20, t3). Round 2: uav 10 alone, free t0..t2: min 3 = t1.
  // UAVs run out; t0 and t2 stay unassigned.
  const Table t = {row(20, true, {4, 2, 7, 1}), row(10, true, {8, 3, 6, 9})};
  expect_greedy(t, 4, {{10, 1}, {20, 3}});
}

TEST(AssignGreedy, IsGreedyNotOptimal) {
  //            t0   t1
  //   uav 1:    1    2
  //   uav 2:    2  100
  // Greedy takes (1,t0)=1 first, leaving uav 2 only t1 = 100: total 101.
  // (The optimum, 1->t1 + 2->t0 = 4, is checked in AssignOptimal.)
  const Table t = {row(1, true, {1, 2}), row(2, true, {2, 100})};
  expect_greedy(t, 2, {{1, 0}, {2, 1}});
  EXPECT_EQ(assignment_cost(t, assign_greedy(t, 2)), 101.0);
}

TEST(AssignGreedy, UavsOutsideDGetTheCentroid) {
  // uav 5 is closest to both targets but outside D: centroid regardless. Its row holds
  // garbage (NaN, negative) that must be ignored, since only the size of an outside row is
  // checked. The two inside UAVs share the targets: greedy takes the min (7,t0)=3, then
  // (9,t1)=5, total 8; the only other full matching, 7->t1 + 9->t0 = 4 + 6 = 10, is worse,
  // so the optimum agrees.
  const Table t = {row(9, true, {6, 5}), row(5, false, {kNaN, -2}), row(7, true, {3, 4})};
  expect_greedy(t, 2, {{5, kCentroid}, {7, 0}, {9, 1}});
  EXPECT_EQ(pairs_of(assign_optimal(t, 2)), (Pairs{{5, kCentroid}, {7, 0}, {9, 1}}));
  // Everyone outside: nothing is assigned even though targets are free.
  const Table out = {row(1, false, {0}), row(2, false, {1})};
  expect_greedy(out, 1, {{1, kCentroid}, {2, kCentroid}});
  EXPECT_EQ(pairs_of(assign_optimal(out, 1)), (Pairs{{1, kCentroid}, {2, kCentroid}}));
}

TEST(AssignGreedy, InsideLeftoversGetTheCentroid) {
  // One target, four inside UAVs in scrambled row order: the closest (uav 1, at 5) takes
  // it; the other three are inside D but left over and fly to C.
  const Table t = {row(3, true, {7}), row(1, true, {5}), row(4, true, {9}), row(2, true, {6})};
  expect_greedy(t, 1, {{1, 0}, {2, kCentroid}, {3, kCentroid}, {4, kCentroid}});
  EXPECT_EQ(pairs_of(assign_optimal(t, 1)),
            (Pairs{{1, 0}, {2, kCentroid}, {3, kCentroid}, {4, kCentroid}}));
}

// --- Exact ties -------------------------------------------------------------------------------

TEST(AssignGreedy, DistanceTieGoesToLowerUavId) {
  // Both UAVs are at exactly 3 from the single target: the lower id (4) wins, whatever the
  // row order; negative ids order numerically (-1 < 4).
  expect_greedy({row(9, true, {3}), row(4, true, {3})}, 1, {{4, 0}, {9, kCentroid}});
  expect_greedy({row(4, true, {3}), row(9, true, {3})}, 1, {{4, 0}, {9, kCentroid}});
  expect_greedy({row(4, true, {3}), row(-1, true, {3})}, 1, {{-1, 0}, {4, kCentroid}});
  // -0.0 and 0.0 are the same distance: a tie, so the lower id wins.
  expect_greedy({row(2, true, {-0.0}), row(1, true, {0.0})}, 1, {{1, 0}, {2, kCentroid}});
}

TEST(AssignGreedy, DistanceTieGoesToLowerTargetIndex) {
  // One UAV equidistant from all targets: the lowest index. With t0 farther, the lowest
  // index among the tied t1, t2.
  expect_greedy({row(1, true, {7, 7, 7})}, 3, {{1, 0}});
  expect_greedy({row(1, true, {9, 7, 7})}, 3, {{1, 1}});
}

TEST(AssignGreedy, AllPairsTiedGiveIdOrderToIndexOrder) {
  // All nine pairs at distance 4. Round 1: lowest id (2), lowest index (t0). Round 2: lowest
  // free id (5), lowest free index (t1). Round 3: uav 8 -> t2. A "higher id wins" rule would
  // give 8 -> t0; a "higher index wins" rule 2 -> t2.
  const Table t = {row(8, true, {4, 4, 4}), row(2, true, {4, 4, 4}), row(5, true, {4, 4, 4})};
  expect_greedy(t, 3, {{2, 0}, {5, 1}, {8, 2}});
}

TEST(AssignGreedy, TieRuleIsAppliedLiterallyEvenWhenItCostsMore) {
  //            t0  t1
  //   uav 1:    1   1
  //   uav 2:    1   5
  // Three pairs tie at 1: (1,t0), (1,t1), (2,t0). Lower uav id first -> uav 1, then lower
  // target index -> t0. uav 2 is left with t1 = 5: total 6, although 1->t1 + 2->t0 = 2.
  const Table t = {row(2, true, {1, 5}), row(1, true, {1, 1})};
  expect_greedy(t, 2, {{1, 0}, {2, 1}});
  EXPECT_EQ(assignment_cost(t, assign_greedy(t, 2)), 6.0);
  EXPECT_EQ(assignment_cost(t, assign_optimal(t, 2)), 2.0);
}

// --- Greedy against the literal definition and between its two strategies --------------------

TEST(AssignGreedy, MatchesLiteralDefinitionAndStrategiesAgreeOnTieHeavyTables) {
  // Integer distances in {0..3} make exact ties the norm; shapes cover few/many targets on
  // both sides of the scan/sort switch (16 rounds).
  std::mt19937_64 rng(20240601);
  std::uniform_int_distribution<int> dn(0, 60), dm(0, 40), dmax(1, 3);
  for (int trial = 0; trial < 400; ++trial) {
    const int n = dn(rng), m = dm(rng);
    const Table t = random_table(rng, n, m, 0.8, dmax(rng));
    const Pairs expected = reference_greedy(t, m);
    for (const auto& [name, fn] : greedy_variants()) {
      const Assignment a = fn(t, m);
      ASSERT_EQ(pairs_of(a), expected) << name << " trial " << trial << " n=" << n << " m=" << m;
      expect_well_formed(t, m, a);
    }
  }
}

TEST(AssignGreedy, StrategiesAgreeOnLargeTables) {
  // The per-tick production shape (10,000 UAVs x 4 targets) and a many-targets shape, with
  // integer distances (ties) and with reals.
  std::mt19937_64 rng(7);
  for (const auto& [n, m] : {std::pair{10000, 4}, std::pair{300, 200}, std::pair{200, 300}}) {
    for (int max_int : {0, 5}) {
      const Table t = random_table(rng, n, m, 0.9, max_int);
      const Pairs scan = pairs_of(internal::assign_greedy_scan(t, m));
      EXPECT_EQ(scan, pairs_of(internal::assign_greedy_sort(t, m))) << n << "x" << m;
      EXPECT_EQ(scan, pairs_of(assign_greedy(t, m))) << n << "x" << m;
      // Hand over to the sort after roughly a third of a pass per round for a few rounds.
      EXPECT_EQ(scan, pairs_of(handover(t, m, static_cast<std::size_t>(n))));
      expect_well_formed(t, m, assign_greedy(t, m));
    }
  }
  // Worst case for the cached scan: identical rows, so every UAV's best target is taken every
  // round. Greedy then gives the lowest ids the targets in index order of their distances.
  Table same;
  for (int id = 0; id < 50; ++id) same.push_back(row(id, true, {3, 1, 2, 1, 0}));
  // Distances sorted: t4=0, t1=1, t3=1, t2=2, t0=3 -> uav 0..4 take t4, t1, t3, t2, t0.
  Pairs expected = {{0, 4}, {1, 1}, {2, 3}, {3, 2}, {4, 0}};
  for (int id = 5; id < 50; ++id) expected.emplace_back(id, kCentroid);
  expect_greedy(same, 5, expected);

  // The same worst case at a size where assign_greedy's budget (about n M log2(n M) steps)
  // runs out after a few rounds and it hands over to the sort: 400 identical rows whose
  // distances to 400 targets are a permutation of 0..399. Round k takes the k-th nearest
  // target for the k-th lowest id, so uav k gets the target at distance k.
  const int big = 400;
  Table rows;
  for (int id = 0; id < big; ++id) {
    DistanceReport r{id, true, {}};
    for (int t = 0; t < big; ++t) r.distances.push_back(static_cast<double>((t * 37) % big));
    rows.push_back(std::move(r));
  }
  std::shuffle(rows.begin(), rows.end(), rng);
  const Assignment a = assign_greedy(rows, big);
  for (int id = 0; id < big; ++id) {
    const int t = a.target_of(id);
    ASSERT_NE(t, kCentroid) << id;
    EXPECT_EQ((t * 37) % big, id) << "uav " << id << " got target " << t;
  }
}

// --- Optimal ----------------------------------------------------------------------------------

TEST(AssignOptimal, HandWorkedSquare) {
  //            t0  t1  t2
  //   uav 1:    4   1   3
  //   uav 2:    2   0   5
  //   uav 3:    3   2   2
  // All 6 permutations (targets of uav 1,2,3): (0,1,2)=6 (0,2,1)=11 (1,0,2)=5 (1,2,0)=9
  // (2,0,1)=7 (2,1,0)=6. Unique optimum 5: 1->t1, 2->t0, 3->t2.
  // Greedy instead: (2,t1)=0, then (3,t2)=2, then uav 1 -> t0 = 4: total 6.
  const Table t = {row(1, true, {4, 1, 3}), row(2, true, {2, 0, 5}), row(3, true, {3, 2, 2})};
  const Assignment opt = assign_optimal(t, 3);
  EXPECT_EQ(pairs_of(opt), (Pairs{{1, 1}, {2, 0}, {3, 2}}));
  EXPECT_EQ(assignment_cost(t, opt), 5.0);
  expect_greedy(t, 3, {{1, 0}, {2, 1}, {3, 2}});
  EXPECT_EQ(assignment_cost(t, assign_greedy(t, 3)), 6.0);
}

TEST(AssignOptimal, HandWorkedMoreUavsThanTargets) {
  //            t0   t1
  //   uav 1:    1    2
  //   uav 2:    2  100
  //   uav 3:   50   60
  // Two pairs among three UAVs: (1t0,2t1)=101 (1t1,2t0)=4 (1t0,3t1)=61 (1t1,3t0)=52
  // (2t0,3t1)=62 (2t1,3t0)=150. Unique optimum 4: 1->t1, 2->t0, uav 3 to the centroid.
  const Table t = {row(3, true, {50, 60}), row(2, true, {2, 100}), row(1, true, {1, 2})};
  EXPECT_EQ(pairs_of(assign_optimal(t, 2)), (Pairs{{1, 1}, {2, 0}, {3, kCentroid}}));
  EXPECT_EQ(assignment_cost(t, assign_optimal(t, 2)), 4.0);
  // Greedy: (1,t0)=1, then t1 goes to the nearer of uav 2 (100) and uav 3 (60).
  expect_greedy(t, 2, {{1, 0}, {2, kCentroid}, {3, 1}});
}

TEST(AssignOptimal, HandWorkedMoreTargetsThanUavs) {
  //            t0   t1  t2
  //   uav 1:    1    2   9
  //   uav 2:  1.5    9   9
  // Pairs (uav1, uav2): (t0,t1)=10 (t0,t2)=10 (t1,t0)=3.5 (t1,t2)=11 (t2,t0)=10.5
  // (t2,t1)=18. Unique optimum 3.5: 1->t1, 2->t0.
  // Greedy: (1,t0)=1, then uav 2 ties at 9 on t1 and t2 -> lower index t1: total 10.
  const Table t = {row(1, true, {1, 2, 9}), row(2, true, {1.5, 9, 9})};
  EXPECT_EQ(pairs_of(assign_optimal(t, 3)), (Pairs{{1, 1}, {2, 0}}));
  EXPECT_EQ(assignment_cost(t, assign_optimal(t, 3)), 3.5);
  expect_greedy(t, 3, {{1, 0}, {2, 1}});
}

TEST(AssignOptimal, SimpleTiesResolveAsDocumented) {
  // A single target equidistant from several UAVs goes to the lowest id (any row order).
  EXPECT_EQ(
      pairs_of(assign_optimal(Table{row(9, true, {3}), row(4, true, {3}), row(6, true, {3})}, 1)),
      (Pairs{{4, 0}, {6, kCentroid}, {9, kCentroid}}));
  // A single UAV equidistant from several targets takes the lowest index among them.
  EXPECT_EQ(pairs_of(assign_optimal(Table{row(1, true, {7, 7, 7})}, 3)), (Pairs{{1, 0}}));
  EXPECT_EQ(pairs_of(assign_optimal(Table{row(1, true, {9, 7, 7})}, 3)), (Pairs{{1, 1}}));
}

TEST(AssignOptimal, EqualsBruteForceOnSmallRandomTables) {
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> dn(0, 6), dm(0, 5), dmax(-2, 4);
  for (int trial = 0; trial < 1500; ++trial) {
    const int n = dn(rng), m = dm(rng);
    const int max_int = std::max(dmax(rng), 0);  // ~40 % reals, else integer ties
    const Table t = random_table(rng, n, m, 0.85, max_int);
    const Assignment a = assign_optimal(t, m);
    expect_well_formed(t, m, a);
    const double best = brute_force_optimum(t, m);
    ASSERT_NEAR(assignment_cost(t, a), best, 1e-9 * (1.0 + best))
        << "trial " << trial << " n=" << n << " m=" << m;
  }
}

TEST(AssignOptimal, NeverWorseThanGreedyOnRandomTables) {
  std::mt19937_64 rng(4242);
  std::uniform_int_distribution<int> dn(0, 40), dm(0, 25), dmax(-3, 4);
  int strictly_better = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int n = dn(rng), m = dm(rng);
    const Table t = random_table(rng, n, m, 0.8, std::max(dmax(rng), 0));
    const Assignment opt = assign_optimal(t, m);
    expect_well_formed(t, m, opt);
    const double c_opt = assignment_cost(t, opt), c_gr = assignment_cost(t, assign_greedy(t, m));
    ASSERT_LE(c_opt, c_gr + 1e-9 * (1.0 + c_gr)) << "trial " << trial;
    strictly_better += c_opt < c_gr - 1e-9 ? 1 : 0;
  }
  // Sanity of the test itself: on random tables greedy is often suboptimal.
  EXPECT_GT(strictly_better, 50);
}

TEST(AssignOptimal, LargeProductionShapeIsWellFormed) {
  // 10,000 UAVs x 4 targets (the Hungarian runs with the 4 targets as rows). The optimum is
  // no worse than greedy, and no better than the sum of the 4 per-target minima (a lower
  // bound: each target's pair costs at least that target's smallest distance).
  std::mt19937_64 rng(3);
  const int m = 4;
  const Table t = random_table(rng, 10000, m, 0.9, 0);
  const Assignment opt = assign_optimal(t, m);
  expect_well_formed(t, m, opt);
  double lower = 0.0;
  for (int j = 0; j < m; ++j) {
    double mn = kInf;
    for (const auto& r : t)
      if (r.inside_area) mn = std::min(mn, r.distances[static_cast<std::size_t>(j)]);
    lower += mn;
  }
  const double c = assignment_cost(t, opt);
  EXPECT_GE(c, lower - 1e-9);
  EXPECT_LE(c, assignment_cost(t, assign_greedy(t, m)) + 1e-9);
}

// --- Row-order independence -------------------------------------------------------------------

TEST(Assign, PermutedRowsGiveIdenticalAnswers) {
  std::mt19937_64 rng(555);
  std::uniform_int_distribution<int> dn(0, 40), dm(0, 20), dmax(-1, 3);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = dn(rng), m = dm(rng);
    Table t = random_table(rng, n, m, 0.8, std::max(dmax(rng), 0));
    const Pairs greedy = pairs_of(assign_greedy(t, m));
    const Pairs optimal = pairs_of(assign_optimal(t, m));
    for (int k = 0; k < 5; ++k) {
      std::shuffle(t.begin(), t.end(), rng);
      for (const auto& [name, fn] : greedy_variants())
        ASSERT_EQ(pairs_of(fn(t, m)), greedy) << name << " trial " << trial;
      ASSERT_EQ(pairs_of(assign_optimal(t, m)), optimal) << "trial " << trial;
      ASSERT_EQ(pairs_of(assign(AssignmentMethod::kOptimal, t, m)), optimal);
    }
  }
}

// --- Dispatcher and cost ----------------------------------------------------------------------

TEST(Assign, DispatchesOnMethod) {
  // A table where the two methods differ (see IsGreedyNotOptimal), so a mix-up shows.
  const Table t = {row(1, true, {1, 2}), row(2, true, {2, 100})};
  EXPECT_EQ(pairs_of(assign(AssignmentMethod::kGreedy, t, 2)), (Pairs{{1, 0}, {2, 1}}));
  EXPECT_EQ(pairs_of(assign(AssignmentMethod::kOptimal, t, 2)), (Pairs{{1, 1}, {2, 0}}));
  expect_invalid([&] { assign(static_cast<AssignmentMethod>(7), t, 2); }, {"7"});
}

TEST(AssignmentCost, SumsAssignedPairsOnly) {
  const Table t = {row(1, true, {1.25, 2}), row(2, true, {2, 100}), row(3, false, {kNaN, kNaN})};
  Assignment a;
  a.entries = {{1, 1}, {2, 0}, {3, kCentroid}};  // 2 + 2; centroid rows add nothing
  EXPECT_EQ(assignment_cost(t, a), 4.0);
  a.entries = {{1, 0}, {2, kCentroid}, {3, kCentroid}};
  EXPECT_EQ(assignment_cost(t, a), 1.25);
  EXPECT_EQ(assignment_cost(t, Assignment{}), 0.0);
}

TEST(AssignmentCost, RejectsAssignmentsThatDoNotFitTheTable) {
  const Table t = {row(1, true, {1, 2}), row(2, true, {2, 100})};
  Assignment a;
  a.entries = {{1, 0}, {5, 1}};
  expect_invalid([&] { assignment_cost(t, a); }, {"uav_id 5", "not in the table"});
  a.entries = {{1, 2}};
  expect_invalid([&] { assignment_cost(t, a); }, {"uav_id 1", "target index 2"});
  const Table dup = {row(1, true, {1}), row(1, true, {2})};
  a.entries = {{1, 0}};
  expect_invalid([&] { assignment_cost(dup, a); }, {"duplicate uav_id 1"});
}

// --- Malformed tables -------------------------------------------------------------------------

// Every entry point must reject the same tables with a message naming the culprit.
void expect_all_reject(const Table& t, int m, std::initializer_list<const char*> needles) {
  for (const auto& variant : greedy_variants()) {  // no structured binding: it is captured
    SCOPED_TRACE(variant.first);
    expect_invalid([&] { variant.second(t, m); }, needles);
  }
  SCOPED_TRACE("optimal");
  expect_invalid([&] { assign_optimal(t, m); }, needles);
  expect_invalid([&] { assign(AssignmentMethod::kOptimal, t, m); }, needles);
}

TEST(AssignValidation, DuplicateUavId) {
  expect_all_reject({row(7, true, {1}), row(3, true, {2}), row(7, false, {3})}, 1,
                    {"duplicate uav_id 7"});
}

TEST(AssignValidation, WrongDistancesSize) {
  // Inside and outside rows alike: the size is checked for every row.
  expect_all_reject({row(1, true, {1, 2}), row(4, true, {1})}, 2, {"uav_id 4", "1 distances"});
  expect_all_reject({row(1, true, {1, 2}), row(4, false, {1, 2, 3})}, 2,
                    {"uav_id 4", "3 distances"});
  expect_all_reject({row(4, true, {})}, 1, {"uav_id 4"});
}

TEST(AssignValidation, NonFiniteOrNegativeDistanceInInsideRow) {
  expect_all_reject({row(1, true, {1, 2}), row(6, true, {1, kNaN})}, 2,
                    {"uav_id 6", "nan", "target index 1"});
  expect_all_reject({row(6, true, {kInf, 1})}, 2, {"uav_id 6", "inf", "target index 0"});
  expect_all_reject({row(6, true, {-kInf, 1})}, 2, {"uav_id 6", "-inf"});
  expect_all_reject({row(6, true, {1, -0.5})}, 2, {"uav_id 6", "-0.5", "target index 1"});
  // The same values in an outside row are fine (ignored).
  const Table ok = {row(6, false, {kNaN, -0.5}), row(2, true, {1, 2})};
  expect_greedy(ok, 2, {{2, 0}, {6, kCentroid}});
  EXPECT_EQ(pairs_of(assign_optimal(ok, 2)), (Pairs{{2, 0}, {6, kCentroid}}));
}

TEST(AssignValidation, NegativeNumTargets) { expect_all_reject({}, -1, {"num_targets", "-1"}); }

TEST(AssignValidation, ReportedErrorDoesNotDependOnRowOrder) {
  // Two problems at once (duplicate id 3, and a bad size in one of its rows): whichever
  // row comes first, the duplicate is reported, so every agent reports the same error.
  Table t = {row(3, true, {1, 2, 3}), row(3, true, {1, 2}), row(1, true, {1, 2})};
  for (int k = 0; k < 3; ++k) {
    std::rotate(t.begin(), t.begin() + 1, t.end());
    expect_invalid([&] { assign_greedy(t, 2); }, {"duplicate uav_id 3"});
  }
}

}  // namespace
}  // namespace swarm
