// RunMetrics and closest_pair (common/run_metrics): each summary.json metric against
// hand-worked ticks, and the closest-pair sweep against brute force.
#include "common/run_metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace swarm {
namespace {

// ---- closest_pair -------------------------------------------------------------------------

std::vector<NeighbourBody> random_bodies(std::mt19937& rng, int n, double extent, bool grid) {
  std::uniform_real_distribution<double> xy(-extent, extent), z(15, 25);
  std::uniform_int_distribution<int> cell(-3, 3);
  std::vector<int> ids(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) ids[static_cast<std::size_t>(i)] = 7 * i + 2;
  std::shuffle(ids.begin(), ids.end(), rng);  // any order of ids
  std::vector<NeighbourBody> out;
  for (int i = 0; i < n; ++i) {
    NeighbourBody b;
    b.id = ids[static_cast<std::size_t>(i)];
    // On a coarse integer grid many distances tie exactly and many x coincide.
    b.p = grid ? Eigen::Vector3d(cell(rng), cell(rng), 20)
               : Eigen::Vector3d(xy(rng), xy(rng), z(rng));
    out.push_back(b);
  }
  return out;
}

TEST(ClosestPair, EqualsBruteForceIncludingTiesAndClosePairs) {
  std::mt19937 rng(17);
  for (int round = 0; round < 300; ++round) {
    const bool grid = round % 2 == 0;
    const int n = 2 + round % 40;
    const auto bodies = random_bodies(rng, n, 50, grid);
    const double radius = grid ? 1.5 : 8.0;
    double best = std::numeric_limits<double>::infinity();
    std::pair<int, int> best_pair;
    std::set<std::pair<int, int>> close;
    for (std::size_t a = 0; a < bodies.size(); ++a) {
      for (std::size_t b = a + 1; b < bodies.size(); ++b) {
        const double d = (bodies[a].p - bodies[b].p).norm();
        const std::pair<int, int> pr(std::min(bodies[a].id, bodies[b].id),
                                     std::max(bodies[a].id, bodies[b].id));
        if (d < best || (d == best && pr < best_pair)) {
          best = d;
          best_pair = pr;
        }
        if (d < radius) close.insert(pr);
      }
    }
    std::vector<std::pair<int, int>> got_close;
    const auto got = closest_pair(bodies, radius, &got_close);
    ASSERT_TRUE(got) << round;
    EXPECT_EQ(got->distance, best) << round;
    EXPECT_EQ(std::pair(got->id_a, got->id_b), best_pair) << round;
    EXPECT_EQ(std::set(got_close.begin(), got_close.end()), close) << round;
    EXPECT_EQ(got_close.size(), close.size()) << round << ": a pair reported twice";
  }
}

// ClosestPairFinder, fed one swarm after another (its reach carries over), against
// closest_pair(): lattices full of exact ties, random swarms, a swarm that suddenly spreads
// out (the reach must widen or fall back) and coincident bodies; with and without threads.
TEST(ClosestPair, GridFinderEqualsTheSweepTickAfterTick) {
  std::mt19937 rng(23);
  ClosestPairFinder finder, threaded;
  WorkerPool pool(3);
  for (int round = 0; round < 240; ++round) {
    const int kind = round % 6;
    auto bodies = random_bodies(rng, 2 + round % 150, kind == 3 ? 5000.0 : 50.0, kind % 2 == 0);
    if (kind == 4) bodies[1].p = bodies[0].p;
    const double radius = kind == 2 ? 0.0 : (kind % 2 == 0 ? 1.5 : 8.0);
    std::vector<std::pair<int, int>> want_close, got_close;
    const auto want = closest_pair(bodies, radius, &want_close);
    const auto got = finder.find(bodies, radius, &got_close);
    ASSERT_EQ(want.has_value(), got.has_value()) << round;
    EXPECT_EQ(got->distance, want->distance) << round;
    EXPECT_EQ(std::pair(got->id_a, got->id_b), std::pair(want->id_a, want->id_b)) << round;
    std::sort(want_close.begin(), want_close.end());
    std::sort(got_close.begin(), got_close.end());
    EXPECT_EQ(got_close, want_close) << round;
    std::vector<std::pair<int, int>> threaded_close;
    const auto by_threads = threaded.find(bodies, radius, &threaded_close, &pool);
    ASSERT_TRUE(by_threads) << round;
    EXPECT_EQ(by_threads->distance, want->distance) << round;
    EXPECT_EQ(std::pair(by_threads->id_a, by_threads->id_b), std::pair(want->id_a, want->id_b)) << round;
    std::sort(threaded_close.begin(), threaded_close.end());
    EXPECT_EQ(threaded_close, want_close) << round;
  }
}

TEST(ClosestPair, FewerThanTwoBodiesHaveNoPair) {
  std::vector<NeighbourBody> none, one{{3, {0, 0, 20}, {0, 0, 20}}};
  EXPECT_FALSE(closest_pair(none, 1.0, nullptr));
  EXPECT_FALSE(closest_pair(one, 1.0, nullptr));
}

// ---- RunMetrics ---------------------------------------------------------------------------

// Targets id 2 at (10, 0) (index 0) and id 4 at (-10, 0) (index 1); centroid (0, 0); D 40 x 40.
const char* kScenario = R"(name: metrics
params: {dt: 1, t_end: 3, D: {l: 40, w: 40}, collision_radius: 2, converge_tol: 1}
uavs:
  - {id: 1, x: 0, y: 0, z: 20}
  - {id: 5, x: 1, y: 0, z: 20}
  - {id: 9, x: 30, y: 0, z: 20}
targets:
  - {id: 2, x: 10, y: 0}
  - {id: 4, x: -10, y: 0}
)";

struct Row {
  Eigen::Vector3d body;
  Eigen::Vector2d gamma, ref;
  int target_index;
  double u = 0.0;
  VehicleStatus status = VehicleStatus::kActive;
};

UavTickRecord uav(int id, const Row& r) {
  UavTickRecord out;
  out.id = id;
  out.status = r.status;
  out.x << r.body.x(), r.body.y(), 0, 0, 0, r.body.z(), 0;
  out.gamma = {r.gamma.x(), r.gamma.y(), r.body.z()};
  out.ref = {r.ref.x(), r.ref.y(), 20};
  out.target_index = r.target_index;
  out.u = InputVector(r.u, -r.u / 2, 0);
  return out;
}

TickRecord tick(std::int64_t k, const Row& a, const Row& b, const Row& c) {
  return TickRecord{k, static_cast<double>(k), {uav(1, a), uav(5, b), uav(9, c)}};
}

const Eigen::Vector2d kT2(10, 0), kT4(-10, 0), kC(0, 0);

// Hand-worked (see each tick):
//  k=0: 1-5 1 m apart (collision). Inside: 1 (T2 1, T4 19), 5 (T2 19, T4 1). Costs 2 / 2.
//  k=1: 5-9 0.5 m apart (collision, the minimum). Inside: 1 (0.5, 19.5), 5 (19.5, 0.5),
//       9 (5, 15). Costs 1 / 1. UAV 9 switches to T2; 1 and 5 converge.
//  k=2: inside 1 (0.5, 19.5), 5 (2, 22). Greedy 0.5 + 22 = 22.5, optimal 19.5 + 2 = 21.5.
//       UAV 9 back to the centroid (2nd switch); 5's error 22 resets its convergence.
//  k=3 (final): UAV 5 faulted (frozen, 0.1 m from 1: no collision counted); the |u| of the
//       final tick is not applied, so it does not count in max_abs_u.
std::vector<TickRecord> hand_worked_ticks() {
  return {
      tick(0, {{0, 0, 20}, {9, 0}, kT2, 0, 3.0}, {{1, 0, 20}, {-9, 0}, kT4, 1, 1.0},
           {{30, 0, 20}, {30, 0}, kC, kCentroid, 1.0}),
      tick(1, {{0, 0, 20}, {9.5, 0}, kT2, 0, 1.0}, {{0, 3, 20}, {-9.5, 0}, kT4, 1, -4.0},
           {{0, 3.5, 20}, {5, 0}, kT2, 0, 1.0}),
      tick(2, {{0, 0, 20}, {9.5, 0}, kT2, 0, 1.0}, {{0, 10, 20}, {12, 0}, kT4, 1, 1.0},
           {{0, 20, 20}, {0, 25}, kC, kCentroid, 1.0}),
      tick(3, {{0, 0, 20}, {9.5, 0}, kT2, 0, 100.0},
           {{0.1, 0, 20}, {12, 0}, kT4, 1, 0.0, VehicleStatus::kFaultMinAltitude},
           {{0, 20, 20}, {0, 25}, kC, kCentroid, 100.0}),
  };
}

class RunMetricsTest : public ::testing::Test {
 protected:
  RunMetricsTest() : scenario_(parse_scenario(kScenario, "metrics.yaml")), metrics_(scenario_) {}
  nlohmann::json run(bool sample_costs, int ticks = 4) {
    const auto all = hand_worked_ticks();
    for (int k = 0; k < ticks; ++k)
      metrics_.observe(all[static_cast<std::size_t>(k)], sample_costs);
    return metrics_.summary();
  }
  Scenario scenario_;
  RunMetrics metrics_;
};

TEST_F(RunMetricsTest, PerUavFinalValuesSwitchesAndConvergence) {
  const auto s = run(true);
  ASSERT_EQ(s["uavs"].size(), 3u);
  const auto& u1 = s["uavs"][0];
  EXPECT_EQ(u1["id"], 1);
  EXPECT_EQ(u1["final_assignment"], 2);  // the target id, not its index
  EXPECT_EQ(u1["final_error_xy"].get<double>(), 0.5);
  EXPECT_EQ(u1["convergence_time"].get<double>(), 1.0);  // from t = 1 on, below 1 m
  EXPECT_EQ(u1["assignment_switches"], 0);
  EXPECT_EQ(u1["max_abs_u"].get<double>(), 3.0);  // the final tick's 100 is not applied
  const auto& u5 = s["uavs"][1];
  EXPECT_EQ(u5["status"], "fault_min_altitude");
  EXPECT_TRUE(u5["convergence_time"].is_null());  // 22 m at t = 2, then faulted
  EXPECT_EQ(u5["max_abs_u"].get<double>(), 4.0);
  const auto& u9 = s["uavs"][2];
  EXPECT_EQ(u9["final_assignment"], -1);
  EXPECT_EQ(u9["assignment_switches"], 2);
  EXPECT_EQ(u9["final_error_xy"].get<double>(), 25.0);
  EXPECT_TRUE(u9["convergence_time"].is_null());
  EXPECT_EQ(s["ticks"], 4);
  EXPECT_EQ(s["t_end"].get<double>(), 3.0);
}

TEST_F(RunMetricsTest, ConvergenceTimeIsTheStartOfTheLastStretchBelowTolerance) {
  const auto s = run(false, 3);  // stop at k = 2: UAV 1 below 1 m since t = 1
  EXPECT_EQ(s["uavs"][0]["convergence_time"].get<double>(), 1.0);
  EXPECT_TRUE(s["uavs"][1]["convergence_time"].is_null());  // below at t = 1, reset at t = 2
}

TEST_F(RunMetricsTest, MinimumPairAndCollisionsOverActiveBodiesOnly) {
  const auto s = run(false);
  EXPECT_EQ(s["min_pair_distance"]["value"].get<double>(), 0.5);
  EXPECT_EQ(s["min_pair_distance"]["t"].get<double>(), 1.0);
  EXPECT_EQ(s["min_pair_distance"]["pair"], (nlohmann::json{5, 9}));
  EXPECT_TRUE(s["collision"].get<bool>());
  // The faulted UAV 5, 0.1 m from UAV 1 at t = 3, is no longer a body of the swarm.
  EXPECT_EQ(s["collision_pairs"], nlohmann::json::parse(R"([{"pair": [1, 5], "first_t": 0.0},
                                                            {"pair": [5, 9], "first_t": 1.0}])"));
}

TEST_F(RunMetricsTest, NoCollisionWhenEveryPairStaysOutsideTheRadius) {
  metrics_.observe(tick(0, {{0, 0, 20}, {9, 0}, kT2, 0}, {{2, 0, 20}, {-9, 0}, kT4, 1},
                        {{30, 0, 20}, {30, 0}, kC, kCentroid}),
                   false);
  const auto s = metrics_.summary();
  EXPECT_FALSE(s["collision"].get<bool>());  // 2 m exactly is not closer than 2 m
  EXPECT_TRUE(s["collision_pairs"].empty());
  EXPECT_EQ(s["min_pair_distance"]["value"].get<double>(), 2.0);
  EXPECT_EQ(s["min_pair_distance"]["pair"], (nlohmann::json{1, 5}));
}

TEST_F(RunMetricsTest, FootprintSpreadAtTheFinalTickOfActiveUavs) {
  const auto s = run(false);
  const auto& f = s["footprint_spread"];
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0]["target"], -1);
  EXPECT_EQ(f[0]["uavs"], nlohmann::json::array({9}));
  EXPECT_EQ(f[0]["max_distance"].get<double>(), 25.0);
  EXPECT_EQ(f[1]["target"], 2);
  EXPECT_EQ(f[1]["position"], (nlohmann::json{10.0, 0.0}));
  EXPECT_EQ(f[1]["uavs"], nlohmann::json::array({1}));
  EXPECT_EQ(f[1]["max_distance"].get<double>(), 0.5);
  EXPECT_EQ(f[1]["rms_distance"].get<double>(), 0.5);
  EXPECT_EQ(f[2]["target"], 4);
  EXPECT_TRUE(f[2]["uavs"].empty());  // its only UAV, 5, is faulted
  EXPECT_TRUE(f[2]["max_distance"].is_null());
  EXPECT_TRUE(f[2]["rms_distance"].is_null());
}

TEST_F(RunMetricsTest, FootprintSpreadRmsOverSeveralUavs) {
  // Two UAVs on target 2, 3 m and 4 m from it: max 4, rms sqrt((9 + 16) / 2).
  metrics_.observe(tick(0, {{0, 0, 20}, {13, 0}, kT2, 0}, {{5, 5, 20}, {10, 4}, kT2, 0},
                        {{30, 0, 20}, {30, 0}, kC, kCentroid}),
                   false);
  const auto s = metrics_.summary();
  const auto& f = s["footprint_spread"][1];
  EXPECT_EQ(f["uavs"], (nlohmann::json{1, 5}));
  EXPECT_EQ(f["max_distance"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(f["rms_distance"].get<double>(), std::sqrt(12.5));
}

TEST_F(RunMetricsTest, AssignmentCostGreedyAndOptimalFinalAndMean) {
  const auto s = run(true, 3);
  const auto& c = s["assignment_cost"];
  EXPECT_EQ(c["samples"], 3);
  EXPECT_EQ(c["greedy"]["final"].get<double>(), 22.5);
  EXPECT_EQ(c["optimal"]["final"].get<double>(), 21.5);  // greedy is not optimal here
  EXPECT_DOUBLE_EQ(c["greedy"]["mean"].get<double>(), (2.0 + 1.0 + 22.5) / 3);
  EXPECT_DOUBLE_EQ(c["optimal"]["mean"].get<double>(), (2.0 + 1.0 + 21.5) / 3);
}

TEST_F(RunMetricsTest, AssignmentCostIsNullWhenNeverSampled) {
  EXPECT_TRUE(run(false)["assignment_cost"].is_null());
}

TEST_F(RunMetricsTest, StatusChangesBecomeEventsAndTheRunHasFaults) {
  const auto s = run(false);
  EXPECT_EQ(s["status"], "completed_with_faults");
  EXPECT_TRUE(metrics_.any_vehicle_fault());
  EXPECT_EQ(s["events"],
            nlohmann::json::parse(R"([{"t": 3.0, "uav": 5, "event": "fault_min_altitude"}])"));
}

TEST_F(RunMetricsTest, ARejoinedVehicleIsAnEventAndCleanRunsAreCompleted) {
  auto ticks = hand_worked_ticks();
  ticks[1].uavs[2].status = VehicleStatus::kLost;
  for (std::size_t k = 0; k < 3; ++k) metrics_.observe(ticks[k], false);
  const auto s = metrics_.summary();
  EXPECT_EQ(s["events"], nlohmann::json::parse(R"([{"t": 1.0, "uav": 9, "event": "lost"},
                                                   {"t": 2.0, "uav": 9, "event": "rejoined"}])"));
  // While lost, UAV 9 is no body: the 0.5 m of t = 1 does not count.
  EXPECT_EQ(s["min_pair_distance"]["value"].get<double>(), 1.0);
  // Its switches count only the ticks it was active: centroid, centroid.
  EXPECT_EQ(s["uavs"][2]["assignment_switches"], 0);

  RunMetrics clean(scenario_);
  for (std::size_t k = 0; k < 3; ++k) clean.observe(hand_worked_ticks()[k], false);
  EXPECT_EQ(clean.summary()["status"], "completed");
  EXPECT_FALSE(clean.any_vehicle_fault());
  EXPECT_TRUE(clean.summary()["events"].empty());
}

TEST_F(RunMetricsTest, RunDescriptionKeys) {
  const auto s = run(false, 1);
  EXPECT_EQ(s["scenario"], "metrics");
  EXPECT_EQ(s["dt"].get<double>(), 1.0);
  EXPECT_EQ(s["collision_radius"].get<double>(), 2.0);
  EXPECT_EQ(s["repulsion"], "gaussian3d");
  EXPECT_EQ(s["assignment"], "greedy");
}

}  // namespace
}  // namespace swarm
