// The test-support library checked on its own: the comparisons can fail (NaN always does),
// the CSV reader is strict, per-test folders live in the build tree and go away, the wait is
// bounded, and the metric recomputation gives hand-worked answers.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>

#include "tests/support/compare.hpp"
#include "tests/support/csv.hpp"
#include "tests/support/test_dir.hpp"
#include "tests/support/trajectory_metrics.hpp"
#include "tests/support/wait.hpp"

namespace swarm::testing {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

TEST(ValuesAgree, OneFormulaAbsoluteBelowOneRelativeAbove) {
  EXPECT_TRUE(values_agree(0.0, 1e-9, 1e-9));
  EXPECT_FALSE(values_agree(0.0, 2e-9, 1e-9));
  EXPECT_TRUE(values_agree(1000.0, 1000.0 + 1e-6, 1e-9));
  EXPECT_FALSE(values_agree(1000.0, 1000.0 + 2e-6, 1e-9));
  EXPECT_EQ(values_agree(5.0, 7.0, 0.1), values_agree(7.0, 5.0, 0.1));  // symmetric
}

TEST(ValuesAgree, ExactModeIsEquality) {
  EXPECT_TRUE(values_agree(0.1 + 0.2, 0.1 + 0.2, 0.0));
  EXPECT_FALSE(values_agree(1.0, std::nextafter(1.0, 2.0), 0.0));
  EXPECT_TRUE(values_agree(0.0, -0.0, 0.0));
}

TEST(ValuesAgree, NaNNeverAgreesInAnyMode) {
  for (double tol : {0.0, 1e-9, 1e300}) {
    EXPECT_FALSE(values_agree(kNaN, kNaN, tol));
    EXPECT_FALSE(values_agree(kNaN, 1.0, tol));
    EXPECT_FALSE(values_agree(1.0, kNaN, tol));
    EXPECT_FALSE(numbers_agree(kNaN, kNaN, tol));
  }
}

TEST(ValuesAgree, InfinityOnlyAgreesWithItself) {
  EXPECT_TRUE(values_agree(kInf, kInf, 0.0));
  EXPECT_FALSE(values_agree(kInf, -kInf, 1e300));
  EXPECT_FALSE(values_agree(kInf, 1e308, 1e300));
}

TEST(ValuesAgree, BadToleranceThrows) {
  EXPECT_THROW(values_agree(1, 1, -1e-9), std::invalid_argument);
  EXPECT_THROW(values_agree(1, 1, kNaN), std::invalid_argument);
  EXPECT_THROW(values_agree(1, 1, kInf), std::invalid_argument);
}

TEST(NumbersAgree, MessageNamesTheQuantityAndBothValues) {
  const auto r = numbers_agree(1.5, 2.5, 1e-9, "final_error_xy");
  ASSERT_FALSE(r);
  const std::string m = r.message();
  EXPECT_NE(m.find("final_error_xy"), std::string::npos) << m;
  EXPECT_NE(m.find("1.5"), std::string::npos) << m;
  EXPECT_NE(m.find("2.5"), std::string::npos) << m;
}

TEST(ReadCsv, HeaderRowsAndStrictNumbers) {
  TestDir dir;
  write(dir / "a.csv", "t,id,x\n0,1,2.5\n0.01,2,nan\n");
  const CsvTable t = read_csv(dir / "a.csv");
  ASSERT_EQ(t.header, (std::vector<std::string>{"t", "id", "x"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.column("x"), 2u);
  EXPECT_EQ(t.number(0, 2), 2.5);
  EXPECT_EQ(t.integer(1, 1), 2);
  EXPECT_TRUE(std::isnan(t.number(1, 2)));
  EXPECT_THROW(t.column("y"), std::out_of_range);
  EXPECT_THROW(t.integer(0, 2), std::invalid_argument);  // "2.5" is not an integer
  EXPECT_THROW(parse_double("1.5x"), std::invalid_argument);
  EXPECT_THROW(parse_double(""), std::invalid_argument);
  EXPECT_THROW(parse_double(" 1"), std::invalid_argument);
  EXPECT_EQ(parse_double("0.30000000000000004"), 0.1 + 0.2);  // round trip is exact
}

TEST(ReadCsv, MissingEmptyAndRaggedFilesThrow) {
  TestDir dir;
  EXPECT_THROW(read_csv(dir / "missing.csv"), std::runtime_error);
  write(dir / "empty.csv", "");
  EXPECT_THROW(read_csv(dir / "empty.csv"), std::runtime_error);
  write(dir / "ragged.csv", "a,b\n1,2\n3\n");
  try {
    read_csv(dir / "ragged.csv");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

TEST(CsvFilesAgree, WithinToleranceAndNot) {
  TestDir dir;
  write(dir / "a.csv", "t,x\n0,1\n1,1000\n");
  write(dir / "b.csv", "t,x\n0,1\n1,1000.0000005\n");
  EXPECT_TRUE(csv_files_agree(dir / "a.csv", dir / "b.csv", 1e-9));
  EXPECT_FALSE(csv_files_agree(dir / "a.csv", dir / "b.csv", 1e-10));
  EXPECT_FALSE(csv_files_agree(dir / "a.csv", dir / "b.csv", 0.0));
  EXPECT_TRUE(csv_files_agree(dir / "a.csv", dir / "a.csv", 0.0));
}

TEST(CsvFilesAgree, ANaNCellIsAlwaysAFailure) {
  TestDir dir;
  write(dir / "a.csv", "t,x\n0,nan\n");
  EXPECT_FALSE(csv_files_agree(dir / "a.csv", dir / "a.csv", 1e-9));  // even against itself
  write(dir / "b.csv", "t,x\n0,1\n");
  EXPECT_FALSE(csv_files_agree(dir / "a.csv", dir / "b.csv", 1e300));
  EXPECT_FALSE(csv_files_agree(dir / "b.csv", dir / "a.csv", 1e300));
}

TEST(CsvFilesAgree, ShapeHeaderTextAndMissingFilesFail) {
  TestDir dir;
  write(dir / "a.csv", "t,x\n0,1\n");
  write(dir / "rows.csv", "t,x\n0,1\n1,1\n");
  write(dir / "header.csv", "t,y\n0,1\n");
  write(dir / "text.csv", "t,x\n0,one\n");
  EXPECT_FALSE(csv_files_agree(dir / "a.csv", dir / "rows.csv", 1.0));
  EXPECT_FALSE(csv_files_agree(dir / "a.csv", dir / "header.csv", 1.0));
  EXPECT_FALSE(csv_files_agree(dir / "a.csv", dir / "text.csv", 1.0));
  EXPECT_FALSE(csv_files_agree(dir / "a.csv", dir / "missing.csv", 1.0));
  const auto r = csv_files_agree(dir / "missing.csv", dir / "a.csv", 1.0);
  EXPECT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("missing.csv"), std::string::npos) << r.message();
}

TEST(FilesIdentical, ComparesBytesNotValues) {
  TestDir dir;
  write(dir / "a.csv", "t,x\n0,1\n0.01,2\n");
  write(dir / "b.csv", "t,x\n0,1\n0.01,2.0\n");  // the same numbers, other bytes
  write(dir / "c.csv", "t,x\n0,1\n0.01,2\n");
  EXPECT_TRUE(csv_files_agree(dir / "a.csv", dir / "b.csv", 0.0));
  EXPECT_TRUE(files_identical(dir / "a.csv", dir / "c.csv"));
  const auto r = files_identical(dir / "a.csv", dir / "b.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("line 3"), std::string::npos) << r.message();
  EXPECT_NE(std::string(r.message()).find("0.01,2.0"), std::string::npos) << r.message();
  write(dir / "short.csv", "t,x\n0,1\n");  // a prefix of a.csv
  EXPECT_FALSE(files_identical(dir / "a.csv", dir / "short.csv"));
  EXPECT_FALSE(files_identical(dir / "short.csv", dir / "a.csv"));
  EXPECT_FALSE(files_identical(dir / "a.csv", dir / "missing.csv"));
}

TEST(TestDir, PerTestFolderInTheBuildTreeEmptiedAndRemoved) {
  std::filesystem::path where;
  {
    const std::filesystem::path expected =
        test_tmp_root() / "TestDir.PerTestFolderInTheBuildTreeEmptiedAndRemoved";
    std::filesystem::create_directories(expected);
    write(expected / "stale", "from an earlier run");
    TestDir dir;
    where = dir.path();
    EXPECT_EQ(where, expected);
    EXPECT_TRUE(std::filesystem::is_directory(where));
    EXPECT_TRUE(std::filesystem::is_empty(where));
    write(dir / "file", "x");
    std::filesystem::create_directories(dir / "sub" / "deeper");
  }
  EXPECT_FALSE(std::filesystem::exists(where));
  EXPECT_EQ(test_tmp_root().filename(), "test-tmp");
  EXPECT_TRUE(test_tmp_root().is_absolute());
  // Never directly in the system temp dir.
  EXPECT_NE(test_tmp_root().parent_path(), std::filesystem::temp_directory_path());
}

TEST(TestDir, SubFoldersAreSeparateAndCleanedUp) {
  std::filesystem::path a_path;
  {
    TestDir a("a"), b("b");
    a_path = a.path();
    EXPECT_NE(a.path(), b.path());
    EXPECT_EQ(a.path().parent_path(), b.path().parent_path());
    EXPECT_EQ(a.path().parent_path().filename(), "TestDir.SubFoldersAreSeparateAndCleanedUp");
  }
  EXPECT_FALSE(std::filesystem::exists(a_path.parent_path()));
  EXPECT_THROW(TestDir("../escape"), std::logic_error);
  EXPECT_THROW(TestDir("/abs"), std::logic_error);
}

TEST(WaitUntil, ReturnsAsSoonAsTheConditionHolds) {
  int calls = 0;
  EXPECT_TRUE(wait_until([&] { return ++calls == 3; }, std::chrono::seconds(10),
                         std::chrono::milliseconds(1)));
  EXPECT_EQ(calls, 3);
  calls = 0;
  EXPECT_TRUE(wait_until([&] { return ++calls > 0; }, std::chrono::milliseconds(0)));
  EXPECT_EQ(calls, 1);  // evaluated at least once, even with no time at all
}

TEST(WaitUntil, GivesUpAtTheDeadline) {
  int calls = 0;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(wait_until(
      [&] {
        ++calls;
        return false;
      },
      std::chrono::milliseconds(100), std::chrono::milliseconds(20)));
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_GE(elapsed, std::chrono::milliseconds(100));
  EXPECT_LT(elapsed, std::chrono::seconds(5));
  EXPECT_GE(calls, 2);
  EXPECT_THROW(wait_until([] { return true; }, std::chrono::milliseconds(-1)),
               std::invalid_argument);
  EXPECT_THROW(
      wait_until([] { return true; }, std::chrono::milliseconds(1), std::chrono::milliseconds(0)),
      std::invalid_argument);
}

// Three UAVs, two targets at (10, 0) (id 2) and (-10, 0) (id 4), centroid (0, 0), D 40 x 40,
// ticks t = 0, 1, 2. Worked by hand:
//  t=0: bodies 1-5 1 m apart (collision, first_t 0). Inside D: 1 (T2 1, T4 19),
//       5 (T2 19, T4 1); 9 outside. Greedy = optimal = 2.
//  t=1: 5-9 0.5 m apart (collision; the minimum). Inside: 1 (0.5, 19.5), 5 (19.5, 0.5),
//       9 (5, 15). Greedy = optimal = 1. UAV 9 switches to target 2; 1 and 5 converge (0.5 < 1).
//  t=2: inside: 1 (0.5, 19.5), 5 (2, 22); 9 outside. Greedy 0.5 + 22 = 22.5, optimal
//       19.5 + 2 = 21.5. UAV 9 switches back to the centroid; 5's error 22 resets it.
const char* kSyntheticScenario = R"(name: synthetic
params: {dt: 1, t_end: 2, D: {l: 40, w: 40}, collision_radius: 2, converge_tol: 1}
uavs:
  - {id: 1, x: 0, y: 0, z: 20}
  - {id: 5, x: 1, y: 0, z: 20}
  - {id: 9, x: 30, y: 0, z: 20}
targets:
  - {id: 2, x: 10, y: 0}
  - {id: 4, x: -10, y: 0}
)";

const char* kSyntheticCsv =
    "t,id,rx,ry,theta,v,omega,rz,vz,gamma_x,gamma_y,ref_x,ref_y,ref_z,assigned\n"
    "0,1,0,0,0,0,0,20,0,9,0,10,0,20,2\n"
    "0,5,1,0,0,0,0,20,0,-9,0,-10,0,20,4\n"
    "0,9,30,0,0,0,0,20,0,30,0,0,0,20,-1\n"
    "1,1,0,0,0,0,0,20,0,9.5,0,10,0,20,2\n"
    "1,5,0,3,0,0,0,20,0,-9.5,0,-10,0,20,4\n"
    "1,9,0,3.5,0,0,0,20,0,5,0,10,0,20,2\n"
    "2,1,0,0,0,0,0,20,0,9.5,0,10,0,20,2\n"
    "2,5,0,10,0,0,0,20,0,12,0,-10,0,20,4\n"
    "2,9,0,20,0,0,0,20,0,0,25,0,0,20,-1\n";

nlohmann::json synthetic_summary() {
  return nlohmann::json::parse(R"({
    "ticks": 3, "t_end": 2.0,
    "uavs": [
      {"id": 1, "final_assignment": 2, "assignment_switches": 0, "final_error_xy": 0.5,
       "convergence_time": 1.0},
      {"id": 5, "final_assignment": 4, "assignment_switches": 0, "final_error_xy": 22.0,
       "convergence_time": null},
      {"id": 9, "final_assignment": -1, "assignment_switches": 2, "final_error_xy": 25.0,
       "convergence_time": null}],
    "min_pair_distance": {"value": 0.5, "t": 1.0, "pair": [5, 9]},
    "collision": true,
    "collision_pairs": [{"pair": [1, 5], "first_t": 0.0}, {"pair": [5, 9], "first_t": 1.0}],
    "footprint_spread": [
      {"target": -1, "position": [0.0, 0.0], "uavs": [9], "max_distance": 25.0, "rms_distance": 25.0},
      {"target": 2, "position": [10.0, 0.0], "uavs": [1], "max_distance": 0.5, "rms_distance": 0.5},
      {"target": 4, "position": [-10.0, 0.0], "uavs": [5], "max_distance": 22.0, "rms_distance": 22.0}],
    "assignment_cost": {"samples": 3, "greedy": {"final": 22.5, "mean": 8.5},
                        "optimal": {"final": 21.5, "mean": 8.166666666666666}}
  })");
}

class Recompute : public ::testing::Test {
 protected:
  Recompute() : scenario_(parse_scenario(kSyntheticScenario, "synthetic.yaml")) {
    write(dir_ / "trajectory.csv", kSyntheticCsv);
  }
  TestDir dir_;
  Scenario scenario_;
};

TEST_F(Recompute, HandWorkedMetrics) {
  const auto m = recompute_metrics(scenario_, read_trajectory(dir_ / "trajectory.csv"));
  EXPECT_EQ(m.ticks, 3);
  EXPECT_EQ(m.t_end, 2.0);
  ASSERT_EQ(m.uavs.size(), 3u);
  EXPECT_EQ(m.uavs[0].convergence_time, 1.0);
  EXPECT_EQ(m.uavs[1].convergence_time, std::nullopt);
  EXPECT_EQ(m.uavs[2].assignment_switches, 2);
  ASSERT_TRUE(m.min_pair);
  EXPECT_EQ(m.min_pair->value, 0.5);
  EXPECT_EQ(m.min_pair->t, 1.0);
  EXPECT_EQ(m.min_pair->id_a, 5);
  EXPECT_EQ(m.min_pair->id_b, 9);
  ASSERT_TRUE(m.assignment_cost);
  EXPECT_EQ(m.assignment_cost->greedy_final, 22.5);
  EXPECT_EQ(m.assignment_cost->optimal_final, 21.5);
  EXPECT_TRUE(metrics_match_summary(m, synthetic_summary(), 1e-12));
}

TEST_F(Recompute, AnyDifferenceIsReported) {
  const auto m = recompute_metrics(scenario_, read_trajectory(dir_ / "trajectory.csv"));
  auto expect_caught = [&](const char* what, auto&& change) {
    nlohmann::json s = synthetic_summary();
    change(s);
    const auto r = metrics_match_summary(m, s, 1e-9);
    EXPECT_FALSE(r) << what;
    EXPECT_NE(std::string(r.message()).find(what), std::string::npos) << r.message();
  };
  expect_caught("min_pair_distance.value",
                [](nlohmann::json& s) { s["min_pair_distance"]["value"] = 0.5 + 1e-8; });
  expect_caught("min_pair_distance.t",
                [](nlohmann::json& s) { s["min_pair_distance"]["t"] = 2.0; });
  expect_caught("uavs[0].final_error_xy",
                [](nlohmann::json& s) { s["uavs"][0]["final_error_xy"] = kNaN; });
  expect_caught("uavs[0].final_assignment", [](nlohmann::json& s) {
    std::swap(s["uavs"][0]["final_assignment"], s["uavs"][1]["final_assignment"]);
  });
  expect_caught("uavs[1].convergence_time",
                [](nlohmann::json& s) { s["uavs"][1]["convergence_time"] = 1.0; });
  expect_caught("collision_pairs", [](nlohmann::json& s) { s["collision_pairs"].erase(0); });
  expect_caught("footprint_spread[2].max_distance",
                [](nlohmann::json& s) { s["footprint_spread"][2]["max_distance"] = 21.0; });
  expect_caught("assignment_cost.optimal.mean",
                [](nlohmann::json& s) { s["assignment_cost"]["optimal"]["mean"] = 8.5; });
  expect_caught("summary", [](nlohmann::json& s) { s.erase("footprint_spread"); });
}

TEST_F(Recompute, RejectsAThinnedOrMalformedTrajectory) {
  auto rows = read_trajectory(dir_ / "trajectory.csv");
  rows.erase(rows.begin() + 3, rows.begin() + 6);  // tick 1 missing: recorded with every = 2
  EXPECT_THROW(recompute_metrics(scenario_, rows), std::invalid_argument);
  write(dir_ / "bad.csv", "t,id,x\n0,1,2\n");
  EXPECT_THROW(read_trajectory(dir_ / "bad.csv"), std::runtime_error);
}

TEST(TrajectoryConsistent, FootprintReferenceAndTimeFollowTheModel) {
  // phi = 45 deg: c = 1, the footprint lies rz ahead along the heading.
  const Scenario s = parse_scenario(R"(name: consistent
params: {phi_deg: 45, dt: 0.5, t_end: 0.5, altitude: 20, D: {l: 40, w: 40}}
uavs:
  - {id: 1, x: 0, y: 0, z: 20}
  - {id: 3, x: 5, y: 0, z: 20, altitude_cmd: 25}
targets:
  - {id: 2, x: 10, y: 0}
  - {id: 4, x: -10, y: 4}
)",
                                    "consistent.yaml");
  const double pi = std::acos(-1.0);
  std::vector<TrajectoryRow> rows{
      {0.0, 1, {0, 0, 0, 10, 0, 20, 0}, 20, 0, 10, 0, 20, 2},
      {0.0, 3, {5, 0, pi / 2, 10, 0, 10, 0}, 5, 10, 0, 2, 25, -1},  // centroid (0, 2)
      {0.5, 1, {5, 0, 0, 10, 0, 20, 0}, 25, 0, -10, 4, 20, 4},
      {0.5, 3, {5, 5, pi, 10, 0, 10, 0}, -5, 5, 0, 2, 25, -1},
  };
  EXPECT_TRUE(trajectory_consistent(s, rows, 1e-12));
  auto broken = rows;
  broken[2].gamma_x = 25.001;
  EXPECT_FALSE(trajectory_consistent(s, broken, 1e-9));
  broken = rows;
  broken[0].assigned = 4;  // the reference is target 2's
  EXPECT_FALSE(trajectory_consistent(s, broken, 1e-9));
  broken = rows;
  broken[1].ref_z = 20;  // UAV 3 is commanded to 25 m
  EXPECT_FALSE(trajectory_consistent(s, broken, 1e-9));
  broken = rows;
  broken[3].t = 1.0;
  EXPECT_FALSE(trajectory_consistent(s, broken, 1e-9));
  broken = rows;
  std::swap(broken[2].id, broken[3].id);
  EXPECT_FALSE(trajectory_consistent(s, broken, 1e-9));
  broken = rows;
  broken[0].gamma_y = kNaN;
  EXPECT_FALSE(trajectory_consistent(s, broken, 1e300));
}

}  // namespace
}  // namespace swarm::testing
