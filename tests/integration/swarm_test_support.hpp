#pragma once
// Support for the multi-process tests: a swarm of real swarm-sim / swarm-agent processes on
// a test's own DDS domain (loopback only), the in-process reference run, and comparisons.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/scenario.hpp"
#include "tests/integration/child_process.hpp"
#include "tests/support/compare.hpp"  // csv_files_agree, files_identical: the one comparison

namespace swarm::testing {

using namespace std::chrono_literals;
using swarm::Scenario;
using swarm::UavSpec;
using swarm::load_scenario;

/// Folder of the swarm binaries (set by CMake).
std::filesystem::path bin_dir();

/// A scale for run lengths: 1 normally, smaller under sanitizers (SWARM_TEST_SHORT=1).
bool short_runs();

/// The DDS domain of a test: SWARM_TEST_DOMAIN_BASE (a CMake cache variable, different in
/// every build tree that may run beside another, e.g. the asan preset) + `offset`, offset
/// 0..kMaxDomainOffset. Each multi-process test has its own offset (the table in
/// tests/integration/CMakeLists.txt), so no two tests — of one tree or of two — share one.
inline constexpr int kMaxDomainOffset = 24;
int test_domain(int offset);

/// The folder of one test's files: test_tmp_root() / name (tests/support/test_dir.hpp:
/// <build tree>/test-tmp), so that the trees and checkouts of one host never share one.
std::filesystem::path test_dir(const std::string& name);

class LocalSwarm {
 public:
  /// Files go to test_dir(test_name), emptied first; `domain` is a test_domain().
  LocalSwarm(const std::string& test_name, int domain);
  /// Kills and reaps whatever still runs; removes the test's folder unless the test failed
  /// (then it stays for the logs, and the next run empties it).
  ~LocalSwarm();

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path out() const { return dir_ / "out"; }
  int domain() const { return domain_; }

  void start_sim(const std::string& scenario, const std::vector<std::string>& sets = {},
                 const std::vector<std::string>& extra = {});
  void start_agent(int id, const std::string& binary = "swarm-agent",
                   const std::string& log_suffix = "", const std::vector<std::string>& extra = {});
  ChildProcess& sim() { return *sim_; }
  ChildProcess& agent(int id) { return agents_.at(id); }
  std::filesystem::path agent_log(int id, const std::string& suffix = "") const;

  /// Waits up to sim_timeout for the sim, then up to agent_timeout (in all) for the agents;
  /// returns the sim's exit status.
  std::optional<int> wait_all(std::chrono::milliseconds sim_timeout,
                              std::chrono::milliseconds agent_timeout = 15s);
  nlohmann::json summary() const;

 private:
  std::filesystem::path dir_;
  int domain_;
  std::optional<ChildProcess> sim_;
  std::map<int, ChildProcess> agents_;
  std::vector<ChildProcess> retired_;  // replaced agents, still reaped
};

/// Runs the scenario in-process (library path) into `out`; returns its summary.
nlohmann::json run_in_process_reference(const std::string& scenario,
                                        const std::vector<std::string>& sets,
                                        const std::filesystem::path& out);

/// Parses an agent's final "rejected N (...)" line into {reason: count} ("total",
/// "nonfinite", ..., "not_owner", "not_sim").
std::map<std::string, long> agent_rejections(const std::filesystem::path& log);
/// Parses an agent's final "sim topics: ..." line: {"not_sim.<topic>", "other_run.<topic>"}
/// for topic scenario_info, run_status, tick_info, uav_state.
std::map<std::string, long> agent_sim_topic_counts(const std::filesystem::path& log);

}  // namespace swarm::testing
