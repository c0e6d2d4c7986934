#include "tests/integration/swarm_test_support.hpp"

#include <signal.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "sim/in_process_run.hpp"
#include "tests/support/csv.hpp"
#include "tests/support/test_dir.hpp"

namespace swarm::testing {

std::filesystem::path bin_dir() { return SWARM_BIN_DIR; }

bool short_runs() {
  const char* v = std::getenv("SWARM_TEST_SHORT");
  return v != nullptr && std::string(v) == "1";
}

int test_domain(int offset) {
  if (offset < 0 || offset > kMaxDomainOffset) {
    throw std::invalid_argument("test_domain: offset " + std::to_string(offset) + " out of range");
  }
  return SWARM_TEST_DOMAIN_BASE + offset;
}

std::filesystem::path test_dir(const std::string& name) { return test_tmp_root() / name; }

LocalSwarm::LocalSwarm(const std::string& test_name, int domain)
    : dir_(test_dir(test_name)), domain_(domain) {
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_ / "logs");
}

LocalSwarm::~LocalSwarm() {
  for (auto& [id, a] : agents_) a.send(SIGKILL);
  for (auto& a : retired_) a.send(SIGKILL);
  if (sim_) sim_->send(SIGKILL);
  // Reaped before the folder goes (SIGKILL is not ignorable: these waits are short).
  for (auto& [id, a] : agents_) a.wait_for(10s);
  for (auto& a : retired_) a.wait_for(10s);
  if (sim_) sim_->wait_for(10s);
  // ChildProcess reaps on destruction; the members go after this body. Sanitizer reports
  // of children (ASan/LSan/UBSan builds print them to the child's stderr = its log) fail
  // the test: a child that exits 0 after a leak report is still a finding.
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir_ / "logs", ec)) {
    const std::string text = read_file(entry.path());
    for (const char* marker : {"ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:"}) {
      const auto at = text.find(marker);
      if (at != std::string::npos) {
        ADD_FAILURE() << entry.path().filename().string() << ": sanitizer report:\n"
                      << text.substr(at > 200 ? at - 200 : 0, 4000);
        break;
      }
    }
  }
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir_, ec);
}

void LocalSwarm::start_sim(const std::string& scenario, const std::vector<std::string>& sets,
                           const std::vector<std::string>& extra) {
  std::vector<std::string> argv{(bin_dir() / "swarm-sim").string(), scenario, "--out",
                                out().string(), "--domain", std::to_string(domain_)};
  for (const auto& s : sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  argv.insert(argv.end(), extra.begin(), extra.end());
  sim_.emplace(argv, dir_ / "logs" / "sim.log");
}

std::filesystem::path LocalSwarm::agent_log(int id, const std::string& suffix) const {
  return dir_ / "logs" / ("agent_" + std::to_string(id) + suffix + ".log");
}

void LocalSwarm::start_agent(int id, const std::string& binary, const std::string& log_suffix,
                             const std::vector<std::string>& extra) {
  std::vector<std::string> argv{(bin_dir() / binary).string(), "--id", std::to_string(id),
                                "--domain", std::to_string(domain_)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  if (auto it = agents_.find(id); it != agents_.end()) {
    retired_.push_back(std::move(it->second));
    agents_.erase(it);
  }
  agents_.emplace(id, ChildProcess(argv, agent_log(id, log_suffix)));
}

std::optional<int> LocalSwarm::wait_all(std::chrono::milliseconds sim_timeout,
                                        std::chrono::milliseconds agent_timeout) {
  std::optional<int> rc = sim_ ? sim_->wait_for(sim_timeout) : std::nullopt;
  // One deadline for all agents: N waits of agent_timeout each would add up past CTest's
  // timeout (24 agents x 15 s = 6 min).
  const auto deadline = std::chrono::steady_clock::now() + agent_timeout;
  auto left = [&] {
    return std::max(std::chrono::milliseconds(0),
                    std::chrono::duration_cast<std::chrono::milliseconds>(
                        deadline - std::chrono::steady_clock::now()));
  };
  for (auto& [id, a] : agents_) {
    if (!a.wait_for(left())) ADD_FAILURE() << "agent " << id << " did not exit in time";
  }
  for (auto& a : retired_) a.wait_for(left());
  return rc;
}

nlohmann::json LocalSwarm::summary() const {
  std::ifstream in(out() / "summary.json");
  if (!in) return nullptr;
  return nlohmann::json::parse(in);
}

nlohmann::json run_in_process_reference(const std::string& scenario,
                                        const std::vector<std::string>& sets,
                                        const std::filesystem::path& out) {
  std::vector<ParamOverride> overrides;
  for (const auto& s : sets) overrides.push_back(parse_override(s));
  const Scenario sc = load_scenario(scenario, overrides);
  RunRecorder recorder(sc, out, 1);
  run_in_process(sc, recorder);
  return recorder.finish({{"mode", "in-process"}});
}

std::map<std::string, long> agent_rejections(const std::filesystem::path& log) {
  std::map<std::string, long> out;
  const std::string text = read_file(log);
  const std::regex line(R"(rejected (\d+) \(nonfinite (\d+), unknown id (\d+), stale tick (\d+), future tick (\d+), malformed (\d+), not owner (\d+), not sim (\d+)\))");
  std::smatch m;
  if (std::regex_search(text, m, line)) {
    const char* names[] = {"total", "nonfinite", "unknown_id", "stale", "future", "malformed", "not_owner", "not_sim"};
    for (int i = 0; i < 8; ++i) out[names[i]] = std::stol(m[i + 1]);
  }
  return out;
}

std::map<std::string, long> agent_sim_topic_counts(const std::filesystem::path& log) {
  std::map<std::string, long> out;
  const std::string text = read_file(log);
  const std::regex line(R"(sim topics: not from the run's sim \(rejected\): scenario info (\d+), run status (\d+), tick info (\d+), uav state (\d+); of other runs \(ignored\): scenario info (\d+), run status (\d+), tick info (\d+), uav state (\d+))");
  std::smatch m;
  if (std::regex_search(text, m, line)) {
    const char* names[] = {"not_sim.scenario_info", "not_sim.run_status", "not_sim.tick_info",
                           "not_sim.uav_state", "other_run.scenario_info", "other_run.run_status",
                           "other_run.tick_info", "other_run.uav_state"};
    for (int i = 0; i < 8; ++i) out[names[i]] = std::stol(m[i + 1]);
  }
  return out;
}

}  // namespace swarm::testing
