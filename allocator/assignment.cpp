#include "allocator/assignment.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "allocator/assignment_internal.hpp"

namespace swarm {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string format_double(double x) {
  std::ostringstream os;
  os << std::setprecision(17) << x;
  return os.str();
}

[[noreturn]] void fail(const char* who, const std::string& what) {
  throw std::invalid_argument(std::string(who) + ": " + what);
}

// The validated, row-order-independent view every method works on.
struct Prepared {
  std::vector<const DistanceReport*> rows;    // every row, by increasing uav_id
  std::vector<const DistanceReport*> inside;  // the inside-D rows, by increasing uav_id
  std::vector<std::size_t> inside_entry;      // inside[i] is result entry inside_entry[i]
  std::size_t num_targets = 0;

  // Every reporting UAV, sorted by id, flying to the centroid until told otherwise.
  Assignment centroid_for_all() const {
    Assignment a;
    a.entries.reserve(rows.size());
    for (const DistanceReport* r : rows) a.entries.push_back({r->uav_id, kCentroid});
    return a;
  }
};

// Rows of `table` by increasing uav_id, as pointers (the rows themselves may be large).
// Sorts contiguous (id, row) keys rather than the pointers, so that comparisons do not chase
// pointers, and skips the sort when the rows already come in id order (the usual case).
std::vector<const DistanceReport*> rows_by_id(std::span<const DistanceReport> table) {
  std::vector<const DistanceReport*> rows;
  rows.reserve(table.size());
  const auto in_order = [&] {
    for (std::size_t k = 1; k < table.size(); ++k)
      if (table[k].uav_id < table[k - 1].uav_id) return false;
    return true;
  };
  if (in_order()) {
    for (const DistanceReport& r : table) rows.push_back(&r);
    return rows;
  }
  std::vector<std::pair<int, std::size_t>> keys;
  keys.reserve(table.size());
  for (std::size_t k = 0; k < table.size(); ++k) keys.emplace_back(table[k].uav_id, k);
  std::sort(keys.begin(), keys.end());
  for (const auto& key : keys) rows.push_back(&table[key.second]);
  return rows;
}

// Sorts the rows by id and checks the table. Duplicates are checked over the whole table
// before any per-row check, so the error reported for a table with several problems does not
// depend on the row order either.
Prepared prepare(std::span<const DistanceReport> table, int num_targets, const char* who) {
  if (num_targets < 0)
    fail(who, "num_targets is " + std::to_string(num_targets) + ", must be >= 0");
  Prepared p;
  p.num_targets = static_cast<std::size_t>(num_targets);
  p.rows = rows_by_id(table);
  for (std::size_t k = 1; k < p.rows.size(); ++k) {
    if (p.rows[k]->uav_id == p.rows[k - 1]->uav_id)
      fail(who, "duplicate uav_id " + std::to_string(p.rows[k]->uav_id) + " in the distance table");
  }
  for (std::size_t k = 0; k < p.rows.size(); ++k) {
    const DistanceReport& r = *p.rows[k];
    if (r.distances.size() != p.num_targets) {
      fail(who, "uav_id " + std::to_string(r.uav_id) + " reports " +
                    std::to_string(r.distances.size()) +
                    " distances, expected num_targets = " + std::to_string(num_targets));
    }
    if (!r.inside_area) continue;  // an outside UAV flies to C: its values are never read
    for (std::size_t t = 0; t < p.num_targets; ++t) {
      const double d = r.distances[t];
      // -0.0 passes (it compares equal to 0.0, and both strategies treat it so).
      if (!std::isfinite(d) || d < 0.0) {
        fail(who, "uav_id " + std::to_string(r.uav_id) + " (inside D) has distance " +
                      format_double(d) + " to target index " + std::to_string(t) +
                      "; must be finite and >= 0");
      }
    }
    p.inside.push_back(&r);
    p.inside_entry.push_back(k);
  }
  return p;
}

// --- Greedy ---------------------------------------------------------------------------------
// Every round takes the lexicographically smallest (distance, uav id, target index) among the
// free pairs. Two ways to find it, which can hand over to each other at any round because the
// process is a deterministic function of its state (which UAVs and targets are free):
//
//  * scan: per inside UAV, cache the smallest (distance, index) over free targets; the round's
//    pair is then the smallest (cached distance, uav id) over free UAVs, found by one pass in
//    id order with a strict '<'. A cache entry goes stale only when its target is taken and is
//    then refreshed (M steps). O(n M) for typical tables, but O(rounds n M) when many UAVs
//    share the same best targets (identical rows: every cache goes stale every round).
//  * sort: sort the free pairs once by the full key — a strict total order, as (uav, target)
//    is unique — and sweep, taking a pair whenever both ends are free. O(n M log(n M)).
//
// `scan_budget` bounds the scan's work (in cache-entry steps); past it, the rest is finished
// by sort. So the maximum size_t is a pure scan and 0 a pure sort.
class Greedy {
 public:
  explicit Greedy(const Prepared& p)
      : p_(p),
        n_(p.inside.size()),
        m_(p.num_targets),
        rounds_(std::min(n_, m_)),
        result_(p.centroid_for_all()),
        target_taken_(m_, 0),
        uav_done_(n_, 0) {}

  Assignment run(std::size_t scan_budget) {
    if (rounds_ == 0) return std::move(result_);
    if (n_ * m_ > scan_budget) {  // cannot even fill the caches within the budget
      finish_by_sort();
    } else {
      scan(scan_budget);
    }
    return std::move(result_);
  }

 private:
  void take(std::size_t i, std::size_t t) {
    uav_done_[i] = 1;
    target_taken_[t] = 1;
    result_.entries[p_.inside_entry[i]].target_index = static_cast<int>(t);
    ++assigned_;
  }

  void scan(std::size_t budget) {
    std::vector<double> best_d(n_);
    std::vector<std::size_t> best_t(n_);
    auto refresh = [&](std::size_t i) {
      const double* d = p_.inside[i]->distances.data();
      double bd = kInf;  // every validated distance is finite, so some free target beats it
      std::size_t bt = m_;
      for (std::size_t t = 0; t < m_; ++t) {
        if (!target_taken_[t] && d[t] < bd) {  // strict: the lower index wins a tie
          bd = d[t];
          bt = t;
        }
      }
      best_d[i] = bd;
      best_t[i] = bt;
    };
    for (std::size_t i = 0; i < n_; ++i) refresh(i);
    std::size_t work = n_ * m_;

    while (assigned_ < rounds_) {
      if (work > budget) {
        finish_by_sort();
        return;
      }
      std::size_t win = n_;
      double win_d = kInf;
      for (std::size_t i = 0; i < n_; ++i) {
        if (uav_done_[i]) continue;
        ++work;
        if (target_taken_[best_t[i]]) {
          refresh(i);
          work += m_;
        }
        if (win == n_ || best_d[i] < win_d) {  // strict: the lower uav id wins a tie
          win = i;
          win_d = best_d[i];
        }
      }
      // A free UAV and a free target exist while assigned_ < rounds_ = min(n, M).
      take(win, best_t[win]);
    }
  }

  void finish_by_sort() {
    struct Pair {
      double d;
      // 32-bit indices keep a pair at 16 bytes; a table with 2^32 rows or targets cannot
      // fit in memory anyway.
      std::uint32_t i;  // rank in p_.inside: the same order as uav id
      std::uint32_t t;
    };
    std::vector<Pair> pairs;
    pairs.reserve((n_ - assigned_) * (m_ - assigned_));
    for (std::size_t i = 0; i < n_; ++i) {
      if (uav_done_[i]) continue;
      const double* d = p_.inside[i]->distances.data();
      for (std::size_t t = 0; t < m_; ++t)
        if (!target_taken_[t])
          pairs.push_back({d[t], static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(t)});
    }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
      if (a.d != b.d) return a.d < b.d;
      if (a.i != b.i) return a.i < b.i;
      return a.t < b.t;
    });
    for (const Pair& pr : pairs) {
      if (assigned_ == rounds_) break;
      if (!uav_done_[pr.i] && !target_taken_[pr.t]) take(pr.i, pr.t);
    }
  }

  const Prepared& p_;
  const std::size_t n_, m_, rounds_;
  Assignment result_;
  std::vector<char> target_taken_, uav_done_;
  std::size_t assigned_ = 0;
};

// Scan budget of assign_greedy: about the cost of one sort of all n M pairs, so the scan
// (measured ~10x faster than the sort on random 10,000 x 32 and ~40x on 1,000 x 1,000) is kept
// unless its worst case shows up, and then the total stays within a small multiple of the
// sort's cost (identical 1,000 x 1,000 rows: pure scan ~3x slower than the sort, hand-over
// within ~1.3x of it).
std::size_t auto_scan_budget(const Prepared& p) {
  const std::size_t pairs = p.inside.size() * p.num_targets;
  return pairs * std::max<std::size_t>(1, std::bit_width(pairs));
}

// --- Optimal: rectangular Hungarian ---------------------------------------------------------
// Shortest-augmenting-path Hungarian with potentials (the e-maxx formulation of
// Jonker-Volgenant) on a rows x cols cost matrix with rows <= cols: every row is matched to a
// distinct column at minimum total cost. The rows are the smaller side, so exactly
// min(#inside, M) pairs are formed. Returns col_of_row.
std::vector<std::size_t> hungarian(const std::vector<double>& cost, std::size_t rows,
                                   std::size_t cols) {
  // With more rows than columns no augmenting path could end and the loop below would not
  // terminate; the caller always puts the smaller side on the rows.
  if (rows > cols) throw std::logic_error("hungarian: more rows than columns");
  // 1-based, with column 0 as the virtual start of each augmenting path.
  std::vector<double> u(rows + 1, 0.0), v(cols + 1, 0.0), minv(cols + 1);
  std::vector<std::size_t> row_of_col(cols + 1, 0), way(cols + 1, 0);
  std::vector<char> used(cols + 1);
  for (std::size_t i = 1; i <= rows; ++i) {
    row_of_col[0] = i;
    std::size_t j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = row_of_col[j0];
      const double* c = &cost[(i0 - 1) * cols];
      double delta = kInf;
      std::size_t j1 = 0;
      // Strict comparisons: among equal candidates the lowest column index is kept, which
      // makes the result a deterministic function of the (id-sorted) matrix.
      for (std::size_t j = 1; j <= cols; ++j) {
        if (used[j]) continue;
        const double cur = c[j - 1] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (j1 == 0 || minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      // An unused column always exists: at most i - 1 < rows <= cols columns are matched.
      for (std::size_t j = 0; j <= cols; ++j) {
        if (used[j]) {
          u[row_of_col[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of_col[j0] != 0);
    do {  // augment along the path back to the virtual column
      const std::size_t j1 = way[j0];
      row_of_col[j0] = row_of_col[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<std::size_t> col_of_row(rows, 0);
  for (std::size_t j = 1; j <= cols; ++j)
    if (row_of_col[j] != 0) col_of_row[row_of_col[j] - 1] = j - 1;
  return col_of_row;
}

Assignment optimal(const Prepared& p) {
  Assignment result = p.centroid_for_all();
  const std::size_t n = p.inside.size();
  const std::size_t m = p.num_targets;
  if (std::min(n, m) == 0) return result;

  // Rows are the smaller side (UAVs when n <= M, else targets), copied to a contiguous
  // matrix so the inner loop walks memory linearly.
  const bool uav_rows = n <= m;
  const std::size_t rows = uav_rows ? n : m;
  const std::size_t cols = uav_rows ? m : n;
  std::vector<double> cost(rows * cols);
  for (std::size_t i = 0; i < n; ++i) {
    const double* d = p.inside[i]->distances.data();
    for (std::size_t t = 0; t < m; ++t) {
      if (uav_rows)
        cost[i * cols + t] = d[t];
      else
        cost[t * cols + i] = d[t];
    }
  }
  const std::vector<std::size_t> col_of_row = hungarian(cost, rows, cols);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t uav = uav_rows ? r : col_of_row[r];
    const std::size_t target = uav_rows ? col_of_row[r] : r;
    result.entries[p.inside_entry[uav]].target_index = static_cast<int>(target);
  }
  return result;
}

}  // namespace

int Assignment::target_of(int uav_id) const {
  const auto it = std::lower_bound(entries.begin(), entries.end(), uav_id,
                                   [](const Entry& e, int id) { return e.uav_id < id; });
  return (it != entries.end() && it->uav_id == uav_id) ? it->target_index : kCentroid;
}

AssignmentMethod parse_assignment_method(std::string_view name) {
  if (name == "greedy") return AssignmentMethod::kGreedy;
  if (name == "optimal") return AssignmentMethod::kOptimal;
  throw std::invalid_argument("unknown assignment method '" + std::string(name) +
                              "' (expected 'greedy' or 'optimal')");
}

std::string_view to_string(AssignmentMethod m) {
  switch (m) {
    case AssignmentMethod::kGreedy:
      return "greedy";
    case AssignmentMethod::kOptimal:
      return "optimal";
  }
  throw std::invalid_argument("to_string: invalid AssignmentMethod value " +
                              std::to_string(static_cast<int>(m)));
}

Assignment assign_greedy(std::span<const DistanceReport> table, int num_targets) {
  const Prepared p = prepare(table, num_targets, "assign_greedy");
  return Greedy(p).run(auto_scan_budget(p));
}

Assignment assign_optimal(std::span<const DistanceReport> table, int num_targets) {
  return optimal(prepare(table, num_targets, "assign_optimal"));
}

Assignment assign(AssignmentMethod method, std::span<const DistanceReport> table, int num_targets) {
  switch (method) {
    case AssignmentMethod::kGreedy:
      return assign_greedy(table, num_targets);
    case AssignmentMethod::kOptimal:
      return assign_optimal(table, num_targets);
  }
  throw std::invalid_argument("assign: invalid AssignmentMethod value " +
                              std::to_string(static_cast<int>(method)));
}

double assignment_cost(std::span<const DistanceReport> table, const Assignment& assignment) {
  const std::vector<const DistanceReport*> rows = rows_by_id(table);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    if (rows[k]->uav_id == rows[k - 1]->uav_id)
      fail("assignment_cost",
           "duplicate uav_id " + std::to_string(rows[k]->uav_id) + " in the distance table");
  }
  double total = 0.0;
  for (const Assignment::Entry& e : assignment.entries) {
    if (e.target_index == kCentroid) continue;
    const auto it =
        std::lower_bound(rows.begin(), rows.end(), e.uav_id,
                         [](const DistanceReport* r, int id) { return r->uav_id < id; });
    if (it == rows.end() || (*it)->uav_id != e.uav_id)
      fail("assignment_cost", "uav_id " + std::to_string(e.uav_id) + " is not in the table");
    const std::vector<double>& d = (*it)->distances;
    if (e.target_index < 0 || static_cast<std::size_t>(e.target_index) >= d.size()) {
      fail("assignment_cost", "uav_id " + std::to_string(e.uav_id) + " is assigned target index " +
                                  std::to_string(e.target_index) + ", but its row has " +
                                  std::to_string(d.size()) + " distances");
    }
    total += d[static_cast<std::size_t>(e.target_index)];
  }
  return total;
}

namespace internal {

Assignment assign_greedy_scan(std::span<const DistanceReport> table, int num_targets) {
  return Greedy(prepare(table, num_targets, "assign_greedy"))
      .run(std::numeric_limits<std::size_t>::max());
}

Assignment assign_greedy_sort(std::span<const DistanceReport> table, int num_targets) {
  return Greedy(prepare(table, num_targets, "assign_greedy")).run(0);
}

Assignment assign_greedy_with_budget(std::span<const DistanceReport> table, int num_targets,
                                     std::size_t scan_budget) {
  return Greedy(prepare(table, num_targets, "assign_greedy")).run(scan_budget);
}

}  // namespace internal

}  // namespace swarm
