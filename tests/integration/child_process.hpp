#pragma once
// A child process for multi-process tests: spawned with its output in a log file, waited
// for with a bound, and killed and reaped on destruction, so no test leaves an orphan.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace swarm::testing {

class ChildProcess {
 public:
  /// Spawns argv[0] (a path) with stdout and stderr appended to `log`. Throws on failure.
  ChildProcess(std::vector<std::string> argv, const std::filesystem::path& log);
  ~ChildProcess();  // SIGKILL if still running, then reap
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// Exit status (0..255), or 128 + signal; std::nullopt if still running after `timeout`.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  bool running();
  void send(int signal) const;
  const std::filesystem::path& log() const { return log_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::filesystem::path log_;
};

/// Reads a whole file ("" if missing).
std::string read_file(const std::filesystem::path& path);

/// Polls `log` until it contains `needle` or `timeout` passes.
bool wait_for_text(const std::filesystem::path& log, const std::string& needle,
                   std::chrono::milliseconds timeout);

}  // namespace swarm::testing
