#pragma once
// A child process for multi-process tests (a thin layer over swarm::process, which see):
// spawned with its output appended to a log file, waited for with a bound, and killed and
// reaped on destruction, so no test leaves an orphan (nor one that outlives a crashed test:
// PR_SET_PDEATHSIG).

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tools/process/process.hpp"

namespace swarm::testing {

class ChildProcess {
 public:
  /// Spawns argv[0] (a path) with stdout and stderr appended to `log` (its folder is created).
  /// Throws swarm::process::SpawnError on failure.
  ChildProcess(std::vector<std::string> argv, const std::filesystem::path& log);
  ChildProcess(ChildProcess&& other) noexcept = default;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() = default;  // SIGKILL if still running, then reap (process::Child)

  pid_t pid() const { return child_.pid(); }
  /// Exit status (0..255), or 128 + signal; std::nullopt if still running after `timeout`.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  bool running();
  void send(int signal) const;  ///< by PID, only while not reaped
  const std::filesystem::path& log() const { return log_; }

 private:
  process::Child child_;
  std::filesystem::path log_;
};

/// Reads a whole file ("" if missing).
std::string read_file(const std::filesystem::path& path);

/// Polls `log` until it contains `needle` or `timeout` passes.
bool wait_for_text(const std::filesystem::path& log, const std::string& needle,
                   std::chrono::milliseconds timeout);

}  // namespace swarm::testing
