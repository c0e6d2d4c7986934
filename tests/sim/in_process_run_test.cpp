// The in-process simulator: time stepping, determinism, faults and output files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>
#include <vector>

#include "common/rk4.hpp"
#include "sim/in_process_run.hpp"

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

std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::path(testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  return dir;
}

std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(InProcessRun, TimeIsKTimesDtAndEachStepIsHeldRk4) {
  const Scenario s = parse_scenario(kTwoUavs, "two_uavs.yaml");
  RunRecorder recorder(s, temp_dir("ticks"), 1);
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
  const auto dir = temp_dir("csv");
  RunRecorder recorder(s, dir, 10);
  std::vector<TickRecord> ticks;
  run_in_process(s, recorder, nullptr, {}, [&](const TickRecord& r) { ticks.push_back(r); });
  recorder.finish();
  const auto rows = read_csv(dir / "trajectory.csv");
  ASSERT_EQ(rows[0].size(), 15u);
  EXPECT_EQ(rows[0][0], "t");
  EXPECT_EQ(rows[0][14], "assigned");
  // ticks 0, 10, ..., 100 and the last, 105: 12 ticks x 2 UAVs
  ASSERT_EQ(rows.size(), 1u + 12 * 2);
  const auto& last = rows.back();
  EXPECT_EQ(std::stod(last[0]), ticks.back().t);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(std::stod(last[2 + i]), ticks.back().uavs[1].x[i]);
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "trajectory.csv.partial"));
}

TEST(InProcessRun, InterruptedRunLeavesNoCompleteLookingOutput) {
  const Scenario s = parse_scenario(kTwoUavs, "two_uavs.yaml");
  const auto dir = temp_dir("interrupted");
  std::atomic<bool> stop{false};
  {
    RunRecorder recorder(s, dir, 1);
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

TEST(InProcessRun, UavOrderInTheFileDoesNotMatter) {
  std::string swapped = kTwoUavs;
  const auto a = swapped.find("  - {id: 7");
  const auto b = swapped.find("  - {id: 3");
  const auto e = swapped.find("targets:");
  swapped = swapped.substr(0, a) + swapped.substr(b, e - b) + swapped.substr(a, b - a) + swapped.substr(e);
  auto final_states = [](const std::string& text) {
    const Scenario s = parse_scenario(text, "x.yaml");
    RunRecorder recorder(s, temp_dir("order"), 50);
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
// control never goes NaN, and the other UAV flies on.
TEST(InProcessRun, AltitudeFloorFaultIsReportedAndVehicleFrozen) {
  std::string text = kTwoUavs;
  text.replace(text.find("theta_deg: 0, v: 10}"), 20, "theta_deg: 0, v: 10, vz: -100}");
  const Scenario s = parse_scenario(text, "fault.yaml", {{"t_end", "3"}});
  const auto [ticks, summary] = run_recorded(s, temp_dir("fault"));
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
  // The healthy UAV still converges on the target.
  EXPECT_LT(ticks.back().uavs[0].x.head<2>().norm(), 60.0);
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
  const auto dir = temp_dir("runaway");
  const auto [ticks, summary] = run_recorded(s, dir);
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
  const std::string csv = [&] {
    std::ifstream in(dir / "trajectory.csv");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("inf"), std::string::npos);
}

}  // namespace
}  // namespace swarm
