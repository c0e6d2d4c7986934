#include "tests/integration/child_process.hpp"

#include <fstream>
#include <sstream>
#include <thread>

namespace swarm::testing {

ChildProcess::ChildProcess(std::vector<std::string> argv, const std::filesystem::path& log)
    : child_(process::Child::spawn({.argv = std::move(argv), .log = log, .append_log = true})), log_(log) {}

std::optional<int> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  const std::optional<process::ExitStatus> st = child_.wait_for(timeout);
  if (!st) return std::nullopt;
  return st->shell_code();
}

bool ChildProcess::running() { return !child_.poll().has_value(); }

void ChildProcess::send(int signal) const { child_.signal(signal); }

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool wait_for_text(const std::filesystem::path& log, const std::string& needle,
                   std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (read_file(log).find(needle) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

}  // namespace swarm::testing
