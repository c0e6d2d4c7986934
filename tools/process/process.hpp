#pragma once
// swarm::process — start, watch and reap child processes (Linux): the one implementation
// behind `swarm run`'s launcher, bare_pattern's `run` and the integration tests' ChildProcess.
//
// A child is started from an argument vector with fork + execv (argv[0] is a path; no shell,
// no PATH search). Its stdin is /dev/null; stdout and stderr go to one log file (or to the
// parent's stderr); no other descriptor is inherited but the one asked for (pass_fd). SIGINT,
// SIGTERM, SIGHUP, SIGQUIT and SIGPIPE are at their default disposition and the signal mask is
// empty, whatever the parent had. PR_SET_PDEATHSIG(SIGTERM):
// the child gets SIGTERM when the parent dies, even by SIGKILL — Linux ties this to the
// THREAD that forked, so spawn from a thread that outlives the children (e.g. main's).
// Children are signalled only by their own PID and only until they are reaped (a reaped PID
// may be reused). A Child that still runs when destroyed is SIGKILLed and reaped.
// Not safe to use one Child from two threads at once.

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::process {

using Seconds = std::chrono::duration<double>;

/// How a reaped child ended (a waitpid status).
class ExitStatus {
 public:
  explicit ExitStatus(int wait_status) : raw_(wait_status) {}
  bool exited() const;    ///< exit() / return from main
  int code() const;       ///< exit status 0..255 if exited(), else -1
  bool signaled() const;  ///< killed by a signal
  int signal() const;     ///< that signal if signaled(), else 0
  bool ok() const { return exited() && code() == 0; }
  /// The shell's convention: code(), or 128 + signal().
  int shell_code() const;
  /// "exited with status 1" | "killed by signal 9 (SIGKILL)".
  std::string describe() const;
  int raw() const { return raw_; }

 private:
  int raw_;
};

/// Thrown when a child cannot be started (the log cannot be opened, fork or exec failed);
/// what() says which and why. Nothing is left running then.
struct SpawnError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SpawnOptions {
  std::vector<std::string> argv{};  ///< argv[0]: path of the executable (must not be empty)
  /// stdout + stderr of the child. Empty: the parent's stderr (both). Created if missing.
  std::filesystem::path log{};
  bool append_log = false;  ///< append to `log` instead of truncating it
  /// A file descriptor of the parent (> 2) that the child keeps open at the same number
  /// (e.g. the write end of a pipe); -1 = none. Every other descriptor above 2 is closed in
  /// the child (close_range CLOEXEC; on kernels before 5.11 only those with FD_CLOEXEC).
  int pass_fd = -1;
};

class Child {
 public:
  /// Starts the child; returns once it has exec'd. Throws SpawnError, std::invalid_argument
  /// (empty argv, pass_fd 0..2).
  static Child spawn(const SpawnOptions& options);

  Child(Child&& other) noexcept;
  Child& operator=(Child&& other) noexcept;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child();  ///< SIGKILL if still running, then reap

  pid_t pid() const { return pid_; }
  bool running() const { return pid_ > 0 && !status_; }
  /// The status once reaped (by poll, wait_for, wait or terminate), else nullopt.
  const std::optional<ExitStatus>& status() const { return status_; }

  /// Reaps the child if it has exited; never blocks. nullopt while it runs.
  std::optional<ExitStatus> poll();
  /// Polls every 10 ms until the child exits or `timeout` passes (0: one poll).
  std::optional<ExitStatus> wait_for(Seconds timeout);
  /// Blocks until the child exits.
  ExitStatus wait();
  /// Sends `sig` by PID if the child has not been reaped; returns false if it has.
  bool signal(int sig) const;
  /// SIGTERM, up to `grace` to exit, then SIGKILL; reaps and returns the status.
  ExitStatus terminate(Seconds grace);

 private:
  Child(pid_t pid) : pid_(pid) {}
  void kill_and_reap() noexcept;
  pid_t pid_ = -1;
  std::optional<ExitStatus> status_;
};

/// SIGTERM to every running child at once, up to `grace` for all of them, then SIGKILL to
/// the rest (`on_sigkill(child)` is called before each) and a blocking reap. On return no
/// child of the list runs.
void terminate_all(std::span<Child* const> children, Seconds grace,
                   const std::function<void(const Child&)>& on_sigkill = {});

/// Sets SIGCHLD to its default disposition for its lifetime. With SIGCHLD at SIG_IGN (which
/// a parent can hand down across exec) the kernel reaps children before waitpid sees them.
class DefaultSigchld {
 public:
  DefaultSigchld();
  ~DefaultSigchld();
  DefaultSigchld(const DefaultSigchld&) = delete;
  DefaultSigchld& operator=(const DefaultSigchld&) = delete;

 private:
  struct sigaction old_ {};
};

/// True if `path` is a regular file this process may execute.
bool is_executable(const std::filesystem::path& path);

}  // namespace swarm::process
