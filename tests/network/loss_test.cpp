// Real datagram loss on the UDP transport: each run goes through tests/network/loss_netns.sh,
// a private network (and PID) namespace whose nftables drop a random fraction of the UDP
// datagrams received. Lockstep with 5 % loss must give the lossless trajectory byte for
// byte; realtime with 10 % loss must end without a vehicle fault or a collision and hold
// every target. Needs root, unshare, ip and nft: skipped (GTEST_SKIP, with the reason)
// otherwise. The figures for BENCHMARKS.md "Loss" come from bench/loss.py, not from here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "tests/integration/child_process.hpp"
#include "tests/integration/swarm_test_support.hpp"
#include "tests/support/csv.hpp"

namespace swarm::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Why the namespace cannot be made here, or "" when it can.
std::string why_unavailable() {
  if (::geteuid() != 0) return "needs root (unshare --net, nft)";
  for (const char* tool : {"unshare", "ip", "nft"}) {
    const std::string probe = std::string("command -v ") + tool + " >/dev/null 2>&1";
    if (std::system(probe.c_str()) != 0) return std::string(tool) + " is missing (tools/install_deps.sh)";
  }
  return "";
}

struct LossyRun {
  int exit_status = -1;
  std::string trajectory;
  nlohmann::json summary;
  long dropped = -1;
};

// `swarm run SCENARIO --mode MODE` inside loss_netns.sh PCT, bounded by `timeout`.
LossyRun run_lossy(const fs::path& dir, int pct, const std::string& scenario,
                   const std::string& mode, const std::vector<std::string>& sets,
                   std::chrono::milliseconds timeout) {
  const fs::path out = dir / (mode + "_" + std::to_string(pct));
  std::vector<std::string> argv{std::string(SWARM_SOURCE_DIR) + "/tests/network/loss_netns.sh",
                                std::to_string(pct), (bin_dir() / "swarm").string(), "run",
                                scenario, "--mode", mode, "--out", out.string(), "--quiet",
                                "--no-replay", "--domain", std::to_string(test_domain(18))};
  for (const std::string& s : sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  const fs::path log = dir / (mode + "_" + std::to_string(pct) + ".log");
  ChildProcess child(argv, log);
  LossyRun r;
  const auto status = child.wait_for(timeout);
  r.exit_status = status ? *status : -1;  // still running: killed (with its namespace) below
  const std::string text = read_text(log);
  std::smatch m;
  if (std::regex_search(text, m, std::regex("dropped ([0-9]+)"))) r.dropped = std::stol(m[1]);
  if (r.exit_status == 0) {
    r.trajectory = read_text(out / "trajectory.csv");
    r.summary = nlohmann::json::parse(read_text(out / "summary.json"));
  } else {
    ADD_FAILURE() << "swarm run with " << pct << " % loss: exit " << r.exit_status << "\n" << text;
  }
  return r;
}

class Loss : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const std::string why = why_unavailable(); !why.empty()) {
      GTEST_SKIP() << "real datagram loss needs a private network namespace: " << why;
    }
    dir_ = test_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path dir_;
};

TEST_F(Loss, LockstepWithFivePercentLossIsTheLosslessTrajectory) {
  const std::vector<std::string> sets{"t_end=" + std::string(short_runs() ? "0.5" : "2")};
  const LossyRun clean = run_lossy(dir_, 0, "paper_fig5", "lockstep", sets, 120s);
  const LossyRun lossy = run_lossy(dir_, 5, "paper_fig5", "lockstep", sets, 300s);
  ASSERT_EQ(clean.exit_status, 0);
  ASSERT_EQ(lossy.exit_status, 0);
  EXPECT_EQ(clean.dropped, 0);
  EXPECT_GT(lossy.dropped, 0) << "no datagram was dropped: the loss rule did not apply";
  EXPECT_FALSE(clean.trajectory.empty());
  EXPECT_TRUE(clean.trajectory == lossy.trajectory) << "5 % loss changed the lockstep trajectory";
  const double slowdown = lossy.summary["distributed"]["wall_s"].get<double>() /
                          clean.summary["distributed"]["wall_s"].get<double>();
  RecordProperty("slowdown_5pct", std::to_string(slowdown));
  std::printf("lockstep paper_fig5: 5 %% loss took %.1fx the lossless tick loop\n", slowdown);
}

TEST_F(Loss, RealtimeWithTenPercentLossKeepsEveryVehicleSafe) {
  const std::string t_end = short_runs() ? "10" : "40";
  // Inside vehicle limits (MODEL.md §11): without them the linear law flies this lattice at
  // 110 m/s even in process, and an assignment that flips on an incomplete table makes a
  // 60 m reference jump that runs away (fault_diverged) — a vehicle without limits.
  const std::vector<std::string> sets{"t_end=" + t_end,      "limits.v_min=0",     "limits.v_max=25",
                                      "limits.omega_max=1.5", "limits.vz_max=5",    "limits.u1_max=10",
                                      "limits.u2_max=5",      "limits.u3_max=5"};
  const LossyRun r = run_lossy(dir_, 10, std::string(SWARM_SOURCE_DIR) + "/bench/scenarios/lattice_10.yaml",
                               "realtime", sets, 240s);
  ASSERT_EQ(r.exit_status, 0);
  EXPECT_GT(r.dropped, 0);
  const nlohmann::json& s = r.summary;
  EXPECT_FALSE(s["collision"].get<bool>()) << s["collision_pairs"].dump();
  for (const auto& u : s["uavs"]) EXPECT_EQ(u["status"], "active") << "uav " << u["id"];
  const double missed = s["distributed"]["missed_fraction"].get<double>();
  RecordProperty("missed_fraction_10pct", std::to_string(missed));
  int failsafes = 0;
  for (const auto& e : s["events"]) failsafes += e["event"] == "failsafe_entered" ? 1 : 0;
  std::printf("realtime lattice_10, 10 %% loss: %.1f %% of controls missed their tick, %d failsafe entries\n",
              100 * missed, failsafes);
  if (short_runs()) return;  // 10 s: the lattice has not reached its targets yet
  // The bar at 10 % loss: at most 30 % of controls late, and every target held within
  // 1 m at the end (footprint_spread: one entry per target, -1 = the centroid; lossless
  // in-process the holders end within 1.3e-5 m).
  EXPECT_LE(missed, 0.30);
  int targets = 0;
  for (const auto& f : s["footprint_spread"]) {
    if (f["target"].get<int>() < 0) continue;
    ++targets;
    const bool held = f["max_distance"].is_number() && f["max_distance"].get<double>() <= 1.0;
    EXPECT_TRUE(held) << "target " << f["target"] << " not held within 1 m: " << f.dump();
  }
  EXPECT_EQ(targets, 4) << s["footprint_spread"].dump();
}

}  // namespace
}  // namespace swarm::testing
