#include "tests/support/trajectory_metrics.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

#include "common/target_motion.hpp"
#include "tests/support/compare.hpp"
#include "tests/support/csv.hpp"

namespace swarm::testing {

namespace {

const std::vector<std::string> kColumns{"t",       "id",    "rx",    "ry",    "theta",
                                        "v",       "omega", "rz",    "vz",    "gamma_x",
                                        "gamma_y", "ref_x", "ref_y", "ref_z", "assigned"};

double hypot2(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

double body_distance(const TrajectoryRow& a, const TrajectoryRow& b) {
  const double dx = a.x[0] - b.x[0], dy = a.x[1] - b.x[1], dz = a.x[5] - b.x[5];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

struct Point {
  double x = 0.0, y = 0.0;
};

// Target positions by index (targets sorted by id) and their mean, the centroid.
std::vector<Point> targets_at(const Scenario& s, double t, Point* centroid) {
  std::vector<Point> out;
  Point sum;
  for (const TargetSpec& spec : s.targets) {
    const TargetKinematics k = target_kinematics(spec, t);
    out.push_back({k.pos.x(), k.pos.y()});
    sum.x += k.pos.x();
    sum.y += k.pos.y();
  }
  const double m = static_cast<double>(out.size());
  *centroid = {sum.x / m, sum.y / m};
  return out;
}

// dist[i][j]: footprint of inside UAV i (id order) to target j.
using Table = std::vector<std::vector<double>>;

double greedy_cost(const Table& dist, std::size_t targets) {
  std::vector<bool> uav_taken(dist.size(), false), target_taken(targets, false);
  double cost = 0.0;
  for (std::size_t round = 0; round < std::min(dist.size(), targets); ++round) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t bi = 0, bj = 0;
    for (std::size_t i = 0; i < dist.size(); ++i) {
      if (uav_taken[i]) continue;
      for (std::size_t j = 0; j < targets; ++j) {
        if (!target_taken[j] && dist[i][j] < best) {  // strict: ties keep the lower id / index
          best = dist[i][j];
          bi = i;
          bj = j;
        }
      }
    }
    uav_taken[bi] = target_taken[bj] = true;
    cost += best;
  }
  return cost;
}

// Minimum total over every assignment of min(#inside, #targets) pairs, by dynamic
// programming over the set of targets taken (exhaustive, O(#inside 2^targets targets)):
// best[mask] is the least cost of giving exactly the targets in `mask` to distinct UAVs
// among those seen so far.
double optimal_cost(const Table& dist, std::size_t targets) {
  const std::size_t full = std::size_t{1} << targets;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> best(full, inf);
  best[0] = 0.0;
  for (const auto& row : dist) {
    std::vector<double> next = best;  // this UAV takes no target
    for (std::size_t mask = 0; mask < full; ++mask) {
      if (best[mask] == inf) continue;
      for (std::size_t j = 0; j < targets; ++j) {
        const std::size_t bit = std::size_t{1} << j;
        if ((mask & bit) == 0) next[mask | bit] = std::min(next[mask | bit], best[mask] + row[j]);
      }
    }
    best = std::move(next);
  }
  const auto pairs = static_cast<int>(std::min(dist.size(), targets));
  double out = inf;
  for (std::size_t mask = 0; mask < full; ++mask) {
    if (std::popcount(mask) == pairs) out = std::min(out, best[mask]);
  }
  return out;
}

// Rows grouped by tick; every tick must list the same UAVs.
std::vector<std::vector<TrajectoryRow>> group_ticks(const Scenario& s,
                                                    const std::vector<TrajectoryRow>& rows) {
  std::vector<std::vector<TrajectoryRow>> ticks;
  for (const TrajectoryRow& r : rows) {
    if (ticks.empty() || ticks.back().front().t != r.t) {
      if (!ticks.empty() && !(r.t > ticks.back().front().t)) {
        throw std::invalid_argument("trajectory times not increasing at t = " +
                                    std::to_string(r.t));
      }
      ticks.emplace_back();
    }
    ticks.back().push_back(r);
  }
  const auto expected = static_cast<std::size_t>(s.params.num_steps() + 1);
  if (ticks.size() != expected) {
    throw std::invalid_argument("trajectory has " + std::to_string(ticks.size()) +
                                " ticks, the run " + std::to_string(expected) +
                                ": recorded with every > 1?");
  }
  for (auto& tick : ticks) {
    std::sort(tick.begin(), tick.end(),
              [](const TrajectoryRow& a, const TrajectoryRow& b) { return a.id < b.id; });
    bool same = tick.size() == ticks.front().size();
    for (std::size_t i = 0; same && i < tick.size(); ++i) same = tick[i].id == ticks.front()[i].id;
    if (!same) throw std::invalid_argument("UAVs differ at t = " + std::to_string(tick.front().t));
  }
  return ticks;
}

void observe_pairs(const std::vector<TrajectoryRow>& tick, double radius, RecomputedMetrics& m) {
  for (std::size_t a = 0; a < tick.size(); ++a) {
    for (std::size_t b = a + 1; b < tick.size(); ++b) {
      const double d = body_distance(tick[a], tick[b]);
      if (!m.min_pair || d < m.min_pair->value) {
        m.min_pair = RecomputedMetrics::Pair{d, tick[a].t, tick[a].id, tick[b].id};
      }
      if (d < radius) {
        const bool known = std::any_of(m.collision_pairs.begin(), m.collision_pairs.end(),
                                       [&](const RecomputedMetrics::Collision& c) {
                                         return c.id_a == tick[a].id && c.id_b == tick[b].id;
                                       });
        if (!known) m.collision_pairs.push_back({tick[a].id, tick[b].id, tick[a].t});
      }
    }
  }
}

// Greedy and optimal cost on the table of one tick.
std::pair<double, double> tick_costs(const Scenario& s, const std::vector<TrajectoryRow>& tick) {
  Point c;
  const std::vector<Point> targets = targets_at(s, tick.front().t, &c);
  Table dist;
  for (const TrajectoryRow& r : tick) {
    const bool inside = std::abs(r.gamma_x - c.x) <= s.params.D_l / 2 &&
                        std::abs(r.gamma_y - c.y) <= s.params.D_w / 2;
    if (!inside) continue;
    std::vector<double> row;
    for (const Point& p : targets) row.push_back(hypot2(r.gamma_x - p.x, r.gamma_y - p.y));
    dist.push_back(std::move(row));
  }
  if (targets.size() > 16) throw std::invalid_argument("more than 16 targets");
  return {greedy_cost(dist, targets.size()), optimal_cost(dist, targets.size())};
}

std::vector<RecomputedMetrics::Spread> spreads(const Scenario& s,
                                               const std::vector<TrajectoryRow>& last) {
  Point c;
  const std::vector<Point> targets = targets_at(s, last.front().t, &c);
  std::vector<RecomputedMetrics::Spread> out;
  for (int index = -1; index < static_cast<int>(targets.size()); ++index) {
    const Point p = index < 0 ? c : targets[static_cast<std::size_t>(index)];
    RecomputedMetrics::Spread sp;
    sp.target = index < 0 ? -1 : s.targets[static_cast<std::size_t>(index)].id;
    sp.x = p.x;
    sp.y = p.y;
    double max_d = 0.0, sum_d2 = 0.0;
    for (const TrajectoryRow& r : last) {
      if (hypot2(r.ref_x - p.x, r.ref_y - p.y) > 1e-9) continue;
      const double d = hypot2(r.gamma_x - p.x, r.gamma_y - p.y);
      sp.uavs.push_back(r.id);
      max_d = std::max(max_d, d);
      sum_d2 += d * d;
    }
    if (!sp.uavs.empty()) {
      sp.max_distance = max_d;
      sp.rms_distance = std::sqrt(sum_d2 / static_cast<double>(sp.uavs.size()));
    }
    out.push_back(sp);
  }
  return out;
}

}  // namespace

std::vector<TrajectoryRow> read_trajectory(const std::filesystem::path& csv) {
  const CsvTable table = read_csv(csv);
  if (table.header != kColumns) throw std::runtime_error(csv.string() + ": unexpected header");
  std::vector<TrajectoryRow> rows;
  rows.reserve(table.rows.size());
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    TrajectoryRow r;
    r.t = table.number(i, 0);
    r.id = static_cast<int>(table.integer(i, 1));
    for (std::size_t k = 0; k < 7; ++k) r.x[k] = table.number(i, 2 + k);
    r.gamma_x = table.number(i, 9);
    r.gamma_y = table.number(i, 10);
    r.ref_x = table.number(i, 11);
    r.ref_y = table.number(i, 12);
    r.ref_z = table.number(i, 13);
    r.assigned = static_cast<int>(table.integer(i, 14));
    rows.push_back(r);
  }
  return rows;
}

RecomputedMetrics recompute_metrics(const Scenario& scenario,
                                    const std::vector<TrajectoryRow>& rows) {
  const auto ticks = group_ticks(scenario, rows);
  RecomputedMetrics m;
  m.ticks = static_cast<long long>(ticks.size());
  m.t_end = ticks.back().front().t;
  for (const TrajectoryRow& r : ticks.front()) m.uavs.push_back({r.id, r.assigned, 0.0, {}, 0});
  RecomputedMetrics::Cost cost;
  double greedy_sum = 0.0, optimal_sum = 0.0;
  for (const auto& tick : ticks) {
    for (std::size_t i = 0; i < tick.size(); ++i) {
      const TrajectoryRow& r = tick[i];
      RecomputedMetrics::Uav& u = m.uavs[i];
      if (r.assigned != u.final_assignment) ++u.assignment_switches;
      u.final_assignment = r.assigned;
      u.final_error_xy = hypot2(r.gamma_x - r.ref_x, r.gamma_y - r.ref_y);
      if (u.final_error_xy < scenario.params.converge_tol) {
        if (!u.convergence_time) u.convergence_time = r.t;
      } else {
        u.convergence_time.reset();
      }
    }
    observe_pairs(tick, scenario.params.collision_radius, m);
    std::tie(cost.greedy_final, cost.optimal_final) = tick_costs(scenario, tick);
    greedy_sum += cost.greedy_final;
    optimal_sum += cost.optimal_final;
    ++cost.samples;
  }
  cost.greedy_mean = greedy_sum / static_cast<double>(cost.samples);
  cost.optimal_mean = optimal_sum / static_cast<double>(cost.samples);
  m.assignment_cost = cost;
  std::sort(m.collision_pairs.begin(), m.collision_pairs.end(),
            [](const RecomputedMetrics::Collision& a, const RecomputedMetrics::Collision& b) {
              return std::pair(a.id_a, a.id_b) < std::pair(b.id_a, b.id_b);
            });
  m.footprint_spread = spreads(scenario, ticks.back());
  return m;
}

::testing::AssertionResult trajectory_consistent(const Scenario& scenario,
                                                 const std::vector<TrajectoryRow>& rows,
                                                 double tol) {
  const double c = 1.0 / std::tan(scenario.params.phi_deg * std::numbers::pi / 180.0);
  const std::size_t n = scenario.uavs.size();
  std::ostringstream out;
  int differences = 0;
  auto check = [&](std::size_t row, const char* what, double got, double want) {
    if (values_agree(got, want, tol) || ++differences > 10) return;
    out << "\n  row " << row + 1 << " " << what << ": " << numbers_agree(got, want, tol).message();
  };
  if (n == 0 || rows.size() % n != 0) {
    return ::testing::AssertionFailure() << rows.size() << " rows for " << n << " UAVs";
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const TrajectoryRow& r = rows[i];
    const UavSpec& spec = scenario.uavs[i % n];
    if (r.id != spec.id && ++differences <= 10) out << "\n  row " << i + 1 << ": id " << r.id;
    check(i, "t", r.t, static_cast<double>(i / n) * scenario.params.dt);
    const double L = c * r.x[5];
    check(i, "gamma_x", r.gamma_x, r.x[0] + L * std::cos(r.x[2]));
    check(i, "gamma_y", r.gamma_y, r.x[1] + L * std::sin(r.x[2]));
    Point centroid;
    const std::vector<Point> targets = targets_at(scenario, r.t, &centroid);
    Point want = centroid;
    if (r.assigned != -1) {
      const auto it = std::find_if(scenario.targets.begin(), scenario.targets.end(),
                                   [&](const TargetSpec& t) { return t.id == r.assigned; });
      if (it == scenario.targets.end()) {
        if (++differences <= 10) out << "\n  row " << i + 1 << ": unknown target " << r.assigned;
        continue;
      }
      want = targets[static_cast<std::size_t>(it - scenario.targets.begin())];
    }
    check(i, "ref_x", r.ref_x, want.x);
    check(i, "ref_y", r.ref_y, want.y);
    check(i, "ref_z", r.ref_z, spec.altitude_cmd);
  }
  if (differences == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << differences << " differences from the model:" << out.str();
}

namespace {

// Collects every difference between recomputed metrics and a summary document.
class Differences {
 public:
  explicit Differences(double tol) : tol_(tol) {}

  void number(const std::string& what, double recomputed, const nlohmann::json& reported) {
    if (!reported.is_number()) {
      add(what, "reported " + reported.dump() + ", recomputed a number");
      return;
    }
    const auto r = numbers_agree(recomputed, reported.get<double>(), tol_, what);
    if (!r) out_ << "\n  " << r.message();
  }
  void optional_number(const std::string& what, const std::optional<double>& recomputed,
                       const nlohmann::json& reported) {
    if (!recomputed) {
      if (!reported.is_null()) add(what, "reported " + reported.dump() + ", recomputed null");
      return;
    }
    number(what, *recomputed, reported);
  }
  template <typename T>
  void exact(const std::string& what, const T& recomputed, const nlohmann::json& reported) {
    if (reported != nlohmann::json(recomputed)) {
      add(what,
          "reported " + reported.dump() + ", recomputed " + nlohmann::json(recomputed).dump());
    }
  }
  void add(const std::string& what, const std::string& text) {
    out_ << "\n  " << what << ": " << text;
  }
  std::string text() const { return out_.str(); }

 private:
  double tol_;
  std::ostringstream out_;
};

void compare_uavs(const RecomputedMetrics& m, const nlohmann::json& uavs, Differences& d) {
  if (uavs.size() != m.uavs.size()) {
    d.add("uavs", std::to_string(uavs.size()) + " reported, " + std::to_string(m.uavs.size()) +
                      " in the trajectory");
    return;
  }
  for (std::size_t i = 0; i < m.uavs.size(); ++i) {
    const auto& r = m.uavs[i];
    const auto& u = uavs.at(i);
    const std::string at = "uavs[" + std::to_string(i) + "].";
    d.exact(at + "id", r.id, u.at("id"));
    d.exact(at + "final_assignment", r.final_assignment, u.at("final_assignment"));
    d.exact(at + "assignment_switches", r.assignment_switches, u.at("assignment_switches"));
    d.number(at + "final_error_xy", r.final_error_xy, u.at("final_error_xy"));
    if (r.convergence_time) {
      d.exact(at + "convergence_time", *r.convergence_time, u.at("convergence_time"));
    } else {
      d.exact(at + "convergence_time", nullptr, u.at("convergence_time"));
    }
  }
}

void compare_pairs(const RecomputedMetrics& m, const nlohmann::json& s, Differences& d) {
  const auto& mp = s.at("min_pair_distance");
  if (!m.min_pair) {
    d.exact("min_pair_distance", nullptr, mp);
  } else if (mp.is_null()) {
    d.add("min_pair_distance", "reported null");
  } else {
    d.number("min_pair_distance.value", m.min_pair->value, mp.at("value"));
    d.exact("min_pair_distance.t", m.min_pair->t, mp.at("t"));
    d.exact("min_pair_distance.pair", std::vector<int>{m.min_pair->id_a, m.min_pair->id_b},
            mp.at("pair"));
  }
  d.exact("collision", !m.collision_pairs.empty(), s.at("collision"));
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& c : m.collision_pairs) {
    pairs.push_back({{"pair", {c.id_a, c.id_b}}, {"first_t", c.first_t}});
  }
  d.exact("collision_pairs", pairs, s.at("collision_pairs"));
}

void compare_spreads(const RecomputedMetrics& m, const nlohmann::json& spread, Differences& d) {
  if (spread.size() != m.footprint_spread.size()) {
    d.add("footprint_spread", "reported " + std::to_string(spread.size()) + " entries");
    return;
  }
  for (std::size_t i = 0; i < m.footprint_spread.size(); ++i) {
    const auto& r = m.footprint_spread[i];
    const auto& f = spread.at(i);
    const std::string at = "footprint_spread[" + std::to_string(i) + "].";
    d.exact(at + "target", r.target, f.at("target"));
    d.number(at + "position[0]", r.x, f.at("position").at(0));
    d.number(at + "position[1]", r.y, f.at("position").at(1));
    d.exact(at + "uavs", r.uavs, f.at("uavs"));
    d.optional_number(at + "max_distance", r.max_distance, f.at("max_distance"));
    d.optional_number(at + "rms_distance", r.rms_distance, f.at("rms_distance"));
  }
}

void compare_costs(const RecomputedMetrics& m, const nlohmann::json& c, Differences& d) {
  if (!m.assignment_cost) {
    d.exact("assignment_cost", nullptr, c);
    return;
  }
  if (c.is_null()) {
    d.add("assignment_cost", "reported null");
    return;
  }
  const auto& r = *m.assignment_cost;
  d.exact("assignment_cost.samples", r.samples, c.at("samples"));
  d.number("assignment_cost.greedy.final", r.greedy_final, c.at("greedy").at("final"));
  d.number("assignment_cost.greedy.mean", r.greedy_mean, c.at("greedy").at("mean"));
  d.number("assignment_cost.optimal.final", r.optimal_final, c.at("optimal").at("final"));
  d.number("assignment_cost.optimal.mean", r.optimal_mean, c.at("optimal").at("mean"));
}

}  // namespace

::testing::AssertionResult metrics_match_summary(const RecomputedMetrics& metrics,
                                                 const nlohmann::json& summary, double tol) {
  Differences d(tol);
  try {
    d.exact("ticks", metrics.ticks, summary.at("ticks"));
    d.exact("t_end", metrics.t_end, summary.at("t_end"));
    compare_uavs(metrics, summary.at("uavs"), d);
    compare_pairs(metrics, summary, d);
    compare_spreads(metrics, summary.at("footprint_spread"), d);
    compare_costs(metrics, summary.at("assignment_cost"), d);
  } catch (const nlohmann::json::exception& e) {
    d.add("summary", e.what());
  }
  const std::string text = d.text();
  if (text.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "summary.json differs from trajectory.csv:" << text;
}

}  // namespace swarm::testing
