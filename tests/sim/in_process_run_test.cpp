// The in-process simulator: time stepping, determinism, faults and output files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "common/rk4.hpp"
#include "sim/in_process_run.hpp"
#include "tests/support/compare.hpp"
#include "tests/support/csv.hpp"
#include "tests/support/test_dir.hpp"

namespace swarm {
namespace {

const char* kTwoUavs = R"(name: two_uavs
description: test
params: {repulsion: gaussian3d, t_end: 2, D: {l: 40, w: 40}}
uavs:
  - {id: 7, x: -50, y: 0, z: 20, theta_deg: 0, v: 10}
  - {id: 3, x: 50, y: 5, z: 20, theta_deg: 180, v: 10}
targets:
  - {id: 1, x: 0, y: 0}
)";

using swarm::testing::TestDir;

void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

TEST(InProcessRun, TimeIsKTimesDtAndEachStepIsHeldRk4) {
  const Scenario s = parse_scenario(kTwoUavs, "two_uavs.yaml");
  const TestDir dir;
  RunRecorder recorder(s, dir.path(), 1);
  std::vector<TickRecord> ticks;
  run_in_process(s, recorder, nullptr, {}, [&](const TickRecord& r) { ticks.push_back(r); });
  ASSERT_EQ(ticks.size(), 201u);
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    EXPECT_EQ(ticks[k].t, static_cast<double>(k) * 0.01);
    ASSERT_EQ(ticks[k].uavs.size(), 2u);
    EXPECT_EQ(ticks[k].uavs[0].id, 3);  // sorted by id
  }
  for (std::size_t k = 0; k + 1 < ticks.size(); ++k) {
    for (std::size_t i = 0; i < 2; ++i) {
      const StateVector next = rk4_step(ticks[k].uavs[i].x, ticks[k].uavs[i].u, 0.01, VehicleParams{});
      EXPECT_EQ(next, ticks[k + 1].uavs[i].x);
    }
  }
}

TEST(InProcessRun, TrajectoryHasEveryKthTickPlusLastAndRoundTripsExactly) {
  const Scenario s = parse_scenario(kTwoUavs, "two_uavs.yaml", {{"t_end", "1.05"}});
  const TestDir dir;
  RunRecorder recorder(s, dir.path(), 10);
  std::vector<TickRecord> ticks;
  run_in_process(s, recorder, nullptr, {}, [&](const TickRecord& r) { ticks.push_back(r); });
  recorder.finish();
  const auto csv = testing::read_csv(dir / "trajectory.csv");
  EXPECT_EQ(csv.header, (std::vector<std::string>{"t", "id", "rx", "ry", "theta", "v", "omega",
                                                  "rz", "vz", "gamma_x", "gamma_y", "ref_x",
                                                  "ref_y", "ref_z", "assigned"}));
  // ticks 0, 10, ..., 100 and the last, 105: 12 ticks x 2 UAVs, in id order
  ASSERT_EQ(csv.rows.size(), 12u * 2);
  const std::vector<std::size_t> recorded{0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 105};
  for (std::size_t n = 0; n < csv.rows.size(); ++n) {
    const TickRecord& tick = ticks.at(recorded[n / 2]);
    const UavTickRecord& u = tick.uavs.at(n % 2);
    // Every cell parses back to exactly the double that was recorded.
    EXPECT_EQ(csv.number(n, 0), tick.t) << "row " << n;
    EXPECT_EQ(csv.integer(n, 1), u.id) << "row " << n;
    for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(csv.number(n, 2 + i), u.x[static_cast<int>(i)]) << "row " << n;
    EXPECT_EQ(csv.number(n, 9), u.gamma.x()) << "row " << n;
    EXPECT_EQ(csv.number(n, 10), u.gamma.y()) << "row " << n;
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(csv.number(n, 11 + i), u.ref[static_cast<int>(i)]) << "row " << n;
    EXPECT_EQ(csv.integer(n, 14), u.target_index == kCentroid ? -1 : 1) << "row " << n;
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "trajectory.csv.partial"));
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json.partial"));
}

TEST(InProcessRun, InterruptedRunLeavesNoCompleteLookingOutput) {
  const Scenario s = parse_scenario(kTwoUavs, "two_uavs.yaml");
  const TestDir dir;
  std::atomic<bool> stop{false};
  {
    RunRecorder recorder(s, dir.path(), 1);
    int n = 0;
    EXPECT_THROW(run_in_process(s, recorder, &stop, [&](const RunProgress&) {
      if (++n == 50) stop = true;
    }),
                 std::runtime_error);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "trajectory.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "trajectory.csv.partial"));
}

// The in-process run is deterministic to the byte: the same scenario run twice writes the
// same trajectory.csv and summary.json, and a file recorded every 10th tick holds exactly
// the lines of the every-tick file at those ticks (and the last).
TEST(InProcessRun, RepeatedRunsAreByteIdentical) {
  const Scenario s = load_scenario("paper_fig5", {{"t_end", "10.05"}});
  const TestDir a("a"), b("b"), thinned("thinned");
  for (const auto* dir : {&a, &b}) {
    RunRecorder recorder(s, dir->path(), 1);
    run_in_process(s, recorder);
    recorder.finish();
  }
  EXPECT_TRUE(testing::files_identical(a / "trajectory.csv", b / "trajectory.csv"));
  EXPECT_TRUE(testing::files_identical(a / "summary.json", b / "summary.json"));
  {
    RunRecorder recorder(s, thinned.path(), 10);
    run_in_process(s, recorder);
    recorder.finish();
  }
  const std::string every = testing::read_text(a / "trajectory.csv");
  std::string expected;
  std::size_t start = 0, line = 0;
  const std::size_t uavs = s.uavs.size(), last_tick = static_cast<std::size_t>(s.params.num_steps());
  while (start < every.size()) {
    const std::size_t end = every.find('\n', start) + 1;
    const std::size_t tick = line == 0 ? 0 : (line - 1) / uavs;
    if (line == 0 || tick % 10 == 0 || tick == last_tick) expected += every.substr(start, end - start);
    start = end;
    ++line;
  }
  EXPECT_EQ(line, 1 + (last_tick + 1) * uavs);
  EXPECT_EQ(testing::read_text(thinned / "trajectory.csv"), expected);
}

// A crowded swarm whose ticks exercise every per-vehicle path split across threads: 3-D
// neighbours, close pairs (collisions), altitude-floor faults, UAVs inside and outside D.
std::string crowded_swarm(int n) {
  std::string text =
      "name: crowded\ndescription: test\n"
      "params: {repulsion: gaussian3d, psi_mode: antisymmetric, t_end: 1, D: {l: 60, w: 60}}\n"
      "targets:\n  - {id: 4, x: 30, y: 10}\n  - {id: 9, x: -20, y: 25}\n  - {id: 2, x: 5, y: -30}\n"
      "uavs:\n";
  for (int i = 0; i < n; ++i) {
    const double x = 3.0 * (i % 20) + (i % 3 == 0 ? 1.3 : 0.0), y = 3.0 * (i / 20);
    text += "  - {id: " + std::to_string(1000 - 3 * i) + ", x: " + std::to_string(x) +
            ", y: " + std::to_string(y) + ", z: " + std::to_string(18 + i % 5) +
            ", theta_deg: " + std::to_string(i * 37 % 360) + ", v: 8" +
            (i % 41 == 0 ? ", vz: -100}" : "}") + "\n";
  }
  return text;
}

TEST(InProcessRun, EveryThreadCountGivesByteIdenticalOutputs) {
  const Scenario s = parse_scenario(crowded_swarm(300), "crowded.yaml");
  const TestDir one("1"), two("2"), three("3");
  for (const auto& [dir, threads] : {std::pair{&one, 1}, std::pair{&two, 2}, std::pair{&three, 3}}) {
    RunRecorder recorder(s, dir->path(), 1);
    run_in_process(s, recorder, nullptr, {}, {}, threads);
    const nlohmann::json summary = recorder.finish();
    // The paths split across threads are taken: faults, collisions, cost samples.
    EXPECT_EQ(summary["status"], "completed_with_faults") << threads;
    EXPECT_TRUE(summary["collision"].get<bool>()) << threads;
    EXPECT_FALSE(summary["assignment_cost"].is_null()) << threads;
  }
  for (const auto* other : {&two, &three}) {
    EXPECT_TRUE(testing::files_identical(one / "trajectory.csv", *other / "trajectory.csv"));
    EXPECT_TRUE(testing::files_identical(one / "summary.json", *other / "summary.json"));
  }
}

TEST(InProcessRun, ThreadsBelowOneThrow) {
  const Scenario s = parse_scenario(kTwoUavs, "two_uavs.yaml");
  const TestDir dir;
  RunRecorder recorder(s, dir.path(), 1);
  EXPECT_THROW(run_in_process(s, recorder, nullptr, {}, {}, 0), std::invalid_argument);
}

// docs/outputs.md: outputs of an earlier run in the same folder are removed when a run
// starts, so a run that then fails leaves nothing from the earlier one behind.
TEST(RunRecorder, RemovesAnEarlierRunsOutputsWhenItStarts) {
  const Scenario s = parse_scenario(kTwoUavs, "two_uavs.yaml");
  const TestDir dir;
  write_file(dir / "trajectory.csv", "t,id\n99,99\n");
  write_file(dir / "summary.json", "{\"stale\": true}\n");
  write_file(dir / "notes.txt", "not an output\n");
  {
    RunRecorder recorder(s, dir.path(), 1);
    // Gone as soon as the recorder exists, before any tick is recorded...
    EXPECT_FALSE(std::filesystem::exists(dir / "trajectory.csv"));
    EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
  }  // ... and not back after a run that never finished.
  EXPECT_FALSE(std::filesystem::exists(dir / "trajectory.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "trajectory.csv.partial"));
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json.partial"));
  EXPECT_TRUE(std::filesystem::exists(dir / "notes.txt"));  // other files are left alone
}

TEST(RunRecorder, ACompletedRunReplacesAnEarlierRunsOutputs) {
  const Scenario s = parse_scenario(kTwoUavs, "two_uavs.yaml", {{"t_end", "0.5"}});
  const TestDir dir;
  write_file(dir / "trajectory.csv", "t,id\n99,99\n");
  write_file(dir / "summary.json", "{\"stale\": true}\n");
  RunRecorder recorder(s, dir.path(), 1);
  run_in_process(s, recorder);
  recorder.finish();
  const auto csv = testing::read_csv(dir / "trajectory.csv");
  EXPECT_EQ(csv.header.size(), 15u);
  EXPECT_EQ(csv.rows.size(), 51u * 2);
  const auto summary = nlohmann::json::parse(testing::read_text(dir / "summary.json"));
  EXPECT_FALSE(summary.contains("stale"));
  EXPECT_EQ(summary["scenario"], "two_uavs");
}

TEST(RunRecorder, BadArgumentsThrow) {
  const Scenario s = parse_scenario(kTwoUavs, "two_uavs.yaml");
  const TestDir dir;
  EXPECT_THROW(RunRecorder(s, dir.path(), 0), std::invalid_argument);
  write_file(dir / "file", "x");  // a file where the output folder should be
  EXPECT_THROW(RunRecorder(s, dir / "file" / "out", 1), std::runtime_error);
}

TEST(InProcessRun, UavOrderInTheFileDoesNotMatter) {
  std::string swapped = kTwoUavs;
  const auto a = swapped.find("  - {id: 7");
  const auto b = swapped.find("  - {id: 3");
  const auto e = swapped.find("targets:");
  swapped = swapped.substr(0, a) + swapped.substr(b, e - b) + swapped.substr(a, b - a) + swapped.substr(e);
  auto final_states = [](const std::string& text) {
    const Scenario s = parse_scenario(text, "x.yaml");
    const TestDir dir;  // one run after the other
    RunRecorder recorder(s, dir.path(), 50);
    TickRecord last;
    run_in_process(s, recorder, nullptr, {}, [&](const TickRecord& r) { last = r; });
    return last;
  };
  const TickRecord r1 = final_states(kTwoUavs), r2 = final_states(swapped);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(r1.uavs[i].x, r2.uavs[i].x);
}

// Runs `s` in process, recording every tick into `dir`; returns the ticks and the summary.
std::pair<std::vector<TickRecord>, nlohmann::json> run_recorded(const Scenario& s,
                                                                const std::filesystem::path& dir) {
  RunRecorder recorder(s, dir, 1);
  std::vector<TickRecord> ticks;
  run_in_process(s, recorder, nullptr, {}, [&](const TickRecord& r) { ticks.push_back(r); });
  return {std::move(ticks), recorder.finish()};
}

// A UAV plunging at 100 m/s overshoots below the floor: it faults, is frozen there, the
// control never goes NaN, and the other UAV flies on to the target.
TEST(InProcessRun, AltitudeFloorFaultIsReportedAndVehicleFrozen) {
  std::string text = kTwoUavs;
  text.replace(text.find("theta_deg: 0, v: 10}"), 20, "theta_deg: 0, v: 10, vz: -100}");
  const Scenario s = parse_scenario(text, "fault.yaml", {{"t_end", "20"}});
  const TestDir dir;
  const auto [ticks, summary] = run_recorded(s, dir.path());
  EXPECT_EQ(summary["status"], "completed_with_faults");
  ASSERT_EQ(summary["events"].size(), 1u);
  EXPECT_EQ(summary["events"][0]["uav"], 7);
  EXPECT_EQ(summary["events"][0]["event"], "fault_min_altitude");
  const double t_fault = summary["events"][0]["t"].get<double>();
  EXPECT_GT(t_fault, 0.1);
  EXPECT_LT(t_fault, 1.5);
  EXPECT_EQ(summary["uavs"][1]["status"], "fault_min_altitude");
  EXPECT_EQ(summary["uavs"][0]["status"], "active");
  bool frozen_seen = false;
  for (std::size_t k = 1; k < ticks.size(); ++k) {
    const auto& v = ticks[k].uavs[1];
    EXPECT_TRUE(v.x.allFinite());
    EXPECT_TRUE(v.u.allFinite());
    if (v.status == VehicleStatus::kFaultMinAltitude) {
      EXPECT_LE(v.x[kRz], s.params.rz_min);
      if (ticks[k - 1].uavs[1].status == VehicleStatus::kFaultMinAltitude) {
        EXPECT_EQ(v.x, ticks[k - 1].uavs[1].x);
        frozen_seen = true;
      }
    }
  }
  EXPECT_TRUE(frozen_seen);
  // The healthy UAV 3 (50 m out at t = 0) flies on and converges on the target at (0, 0):
  // its footprint ends on its reference, the target, and stays within converge_tol (1 m)
  // from some time on. A UAV that stopped with the faulted one would be ~50 m off.
  const auto& healthy = ticks.back().uavs[0];
  ASSERT_EQ(healthy.id, 3);
  EXPECT_EQ(healthy.status, VehicleStatus::kActive);
  EXPECT_EQ(healthy.target_index, 0);
  EXPECT_EQ(healthy.ref.head<2>(), Eigen::Vector2d(0, 0));
  EXPECT_LT((healthy.gamma.head<2>() - healthy.ref.head<2>()).norm(), 1e-3);
  EXPECT_LT(summary["uavs"][0]["final_error_xy"].get<double>(), 1e-3);
  ASSERT_TRUE(summary["uavs"][0]["convergence_time"].is_number());
  EXPECT_LT(summary["uavs"][0]["convergence_time"].get<double>(), 15.0);
}

// The paper's linear law asked to reverse towards a target 940 m behind: ~940 m/s^2 under
// the zero-order hold, and the speed/heading run away (|v| ~ 1e43 m/s by t = 0.33 s). The
// vehicle is faulted at kDivergenceLimit, frozen, and nothing non-finite is recorded.
TEST(InProcessRun, RunawayDynamicsAreFaultedNotPropagated) {
  const Scenario s = parse_scenario(R"(
name: runaway
params: {t_end: 1.0, repulsion: none, D: {l: 4000, w: 4000}}
uavs:
  - {id: 1, x: -60, y: -15, z: 20, theta_deg: 0, v: 10}
targets:
  - {id: 1, x: -1000, y: 0}
)", "runaway.yaml");
  const TestDir dir;
  const auto [ticks, summary] = run_recorded(s, dir.path());
  EXPECT_EQ(summary["status"], "completed_with_faults");
  ASSERT_EQ(summary["events"].size(), 1u);
  EXPECT_EQ(summary["events"][0]["event"], "fault_diverged");
  EXPECT_EQ(summary["uavs"][0]["status"], "fault_diverged");
  std::size_t faulted_at = 0;
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    const auto& v = ticks[k].uavs[0];
    ASSERT_TRUE(v.x.allFinite()) << "tick " << k;
    ASSERT_TRUE(v.u.allFinite()) << "tick " << k;
    EXPECT_LE(v.x.cwiseAbs().maxCoeff(), kDivergenceLimit) << "tick " << k;
    if (v.status == VehicleStatus::kFaultDiverged && faulted_at == 0) faulted_at = k;
    if (faulted_at != 0 && k > faulted_at) {
      EXPECT_EQ(v.status, VehicleStatus::kFaultDiverged);
      EXPECT_EQ(v.x, ticks[faulted_at].uavs[0].x) << "tick " << k;
    }
  }
  ASSERT_GT(faulted_at, 0u);
  EXPECT_LT(faulted_at, ticks.size() - 1);
  // The trajectory file holds only finite numbers.
  const std::string csv = testing::read_text(dir / "trajectory.csv");
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("inf"), std::string::npos);
}

}  // namespace
}  // namespace swarm
