#include "tools/swarm/launcher.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "tools/swarm/commands.hpp"

namespace swarm::cli {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kPollInterval = std::chrono::milliseconds(20);
constexpr const char* kSimName = "swarm-sim";
constexpr const char* kAgentName = "swarm-agent";
constexpr const char* kProgressPrefix = "[swarm-sim]";
constexpr int kAgentExitDuplicateId = 3;
constexpr std::size_t kSimLogTailLines = 10;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

/// "exited with status 1" / "killed by signal 9 (SIGKILL)".
std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    std::string text = "killed by signal " + std::to_string(sig);
    if (const char* abbrev = sigabbrev_np(sig)) text += std::string(" (SIG") + abbrev + ")";
    return text;
  }
  return "ended with wait status " + std::to_string(status);
}

bool exited_ok(int status) { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// The last `n` lines of a text file (at most its last 64 KiB are read).
std::vector<std::string> last_lines(const fs::path& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff start = std::max<std::streamoff>(0, size - 64 * 1024);
  in.seekg(start);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::deque<std::string> lines;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    lines.emplace_back(text, pos, end - pos);
    if (lines.size() > n) lines.pop_front();
    pos = end + 1;
  }
  return {lines.begin(), lines.end()};
}

void print_log_tail(const fs::path& log) {
  const std::vector<std::string> lines = last_lines(log, kSimLogTailLines);
  if (lines.empty()) {
    std::cerr << "  (" << log.string() << " is empty)\n";
    return;
  }
  std::cerr << "last lines of " << log.string() << ":\n";
  for (const std::string& line : lines) std::cerr << "  | " << line << "\n";
}

/// Follows a growing log file and copies its lines that start with `prefix` to stderr.
class LogRelay {
 public:
  LogRelay(const fs::path& path, bool enabled) : enabled_(enabled) {
    if (enabled_) fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  }
  ~LogRelay() {
    if (fd_ >= 0) ::close(fd_);
  }
  LogRelay(const LogRelay&) = delete;
  LogRelay& operator=(const LogRelay&) = delete;

  void poll() {
    if (fd_ < 0) return;
    char buf[4096];
    for (;;) {
      const ssize_t got = ::read(fd_, buf, sizeof buf);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) break;
      partial_.append(buf, static_cast<std::size_t>(got));
      std::size_t pos = 0;
      for (std::size_t nl; (nl = partial_.find('\n', pos)) != std::string::npos; pos = nl + 1) {
        emit(std::string_view(partial_).substr(pos, nl - pos));
      }
      partial_.erase(0, pos);
      if (partial_.size() > 64 * 1024) partial_.clear();  // no newline in sight: drop it
    }
  }

  /// Reads what is left, including a last line without a newline.
  void finish() {
    poll();
    if (!partial_.empty()) emit(partial_);
    partial_.clear();
  }

 private:
  void emit(std::string_view line) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    // Progress lines, and the sim's warnings (agents lost or leaving, a risky domain).
    if (line.starts_with(kProgressPrefix) || line.find(" warning [swarm-sim] ") != std::string_view::npos) {
      std::cerr << line << "\n";
    }
  }
  bool enabled_;
  int fd_ = -1;
  std::string partial_;
};

struct Child {
  std::string name;  ///< "sim" or "agent <id>"
  int uav_id = -1;   ///< -1 for the sim
  fs::path log;
  pid_t pid = -1;
  bool running = false;
  int status = 0;  ///< waitpid status once reaped
  bool is_sim() const { return uav_id < 0; }
  std::string label() const { return name + " (pid " + std::to_string(pid) + ")"; }
};

using ChildFilter = std::function<bool(const Child&)>;
const ChildFilter kAll = [](const Child&) { return true; };
const ChildFilter kAgents = [](const Child& c) { return !c.is_sim(); };

/// Owns the spawned processes: signals them only by their own PID, and reaps every one of
/// them, at the latest in its destructor (SIGTERM, then SIGKILL).
class Children {
 public:
  explicit Children(double destructor_grace_s) : destructor_grace_s_(destructor_grace_s) {}
  Children(const Children&) = delete;
  Children& operator=(const Children&) = delete;

  ~Children() {
    try {
      if (running_count(kAll) == 0) return;
      std::cerr << "stopping " << running_count(kAll) << " process(es)\n";
      terminate(kAll, destructor_grace_s_, nullptr);
    } catch (...) {
      // Last resort, nothing may throw here: kill and reap whatever still runs.
      for (Child& c : children_) {
        if (!c.running) continue;
        ::kill(c.pid, SIGKILL);
        while (::waitpid(c.pid, &c.status, 0) < 0 && errno == EINTR) {
        }
        c.running = false;
      }
    }
  }

  /// Starts `exe args...` with stdout + stderr into `log` (truncated), stdin from /dev/null.
  /// Throws std::runtime_error (with the reason) if it cannot be started.
  Child& spawn(std::string name, int uav_id, const std::string& exe,
               const std::vector<std::string>& args, const fs::path& log) {
    // Everything the child needs is prepared here: between fork and exec only
    // async-signal-safe calls are allowed.
    std::vector<std::string> full;
    full.push_back(exe);
    full.insert(full.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : full) argv.push_back(a.data());
    argv.push_back(nullptr);

    const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0) throw std::runtime_error("cannot write " + log.string() + ": " + errno_text(errno));
    const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    int report[2] = {-1, -1};  // exec failure: the child writes its errno here
    if (null_fd < 0 || ::pipe2(report, O_CLOEXEC) != 0) {
      const int err = errno;
      ::close(log_fd);
      if (null_fd >= 0) ::close(null_fd);
      throw std::runtime_error("cannot start " + exe + ": " + errno_text(err));
    }
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigset_t no_signals;
    sigemptyset(&no_signals);
    const pid_t parent = ::getpid();

    const pid_t pid = ::fork();
    if (pid == 0) {
      // Child. Dies with the launcher even if that one is SIGKILLed (no orphans).
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(127);  // the launcher died before prctl
      ::sigaction(SIGINT, &dfl, nullptr);
      ::sigaction(SIGTERM, &dfl, nullptr);
      ::sigprocmask(SIG_SETMASK, &no_signals, nullptr);
      if (::dup2(null_fd, STDIN_FILENO) < 0 || ::dup2(log_fd, STDOUT_FILENO) < 0 ||
          ::dup2(log_fd, STDERR_FILENO) < 0) {
        const int err = errno;
        [[maybe_unused]] const ssize_t w = ::write(report[1], &err, sizeof err);
        ::_exit(127);
      }
      ::execv(argv[0], argv.data());
      const int err = errno;
      [[maybe_unused]] const ssize_t w = ::write(report[1], &err, sizeof err);
      ::_exit(127);
    }
    const int fork_errno = errno;
    ::close(report[1]);
    ::close(log_fd);
    ::close(null_fd);
    if (pid < 0) {
      ::close(report[0]);
      throw std::runtime_error("cannot start " + exe + ": fork: " + errno_text(fork_errno));
    }
    int child_errno = 0;
    ssize_t got;
    while ((got = ::read(report[0], &child_errno, sizeof child_errno)) < 0 && errno == EINTR) {
    }
    ::close(report[0]);
    if (got > 0) {  // exec failed; the child has exited (or is about to)
      int st = 0;
      while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
      }
      throw std::runtime_error("cannot start " + exe + ": " + errno_text(child_errno));
    }
    Child c;
    c.name = std::move(name);
    c.uav_id = uav_id;
    c.log = log;
    c.pid = pid;
    c.running = true;
    children_.push_back(std::move(c));
    return children_.back();
  }

  /// Reaps the children that have exited since the last call (without blocking).
  std::vector<Child*> reap() {
    std::vector<Child*> exited;
    for (Child& c : children_) {
      if (!c.running) continue;
      int st = 0;
      const pid_t r = ::waitpid(c.pid, &st, WNOHANG);
      if (r == c.pid || (r < 0 && errno == ECHILD)) {
        c.running = false;
        c.status = r == c.pid ? st : 0;
        exited.push_back(&c);
      }
    }
    return exited;
  }

  std::size_t running_count(const ChildFilter& which) const {
    return static_cast<std::size_t>(std::count_if(
        children_.begin(), children_.end(), [&](const Child& c) { return c.running && which(c); }));
  }

  /// Sends `sig` to every running child selected by `which`: by PID, and only to children
  /// not yet reaped (so the PID cannot have been reused).
  void send(int sig, const ChildFilter& which) {
    for (Child& c : children_) {
      if (c.running && which(c)) ::kill(c.pid, sig);
    }
  }

  /// Polls until no child selected by `which` runs, `timeout_s` passes, or `*stop` becomes
  /// true. Returns the children reaped meanwhile (of any kind); calls `on_poll` every round.
  std::vector<Child*> wait(const ChildFilter& which, double timeout_s, const std::atomic<bool>* stop,
                           const std::function<void()>& on_poll) {
    std::vector<Child*> exited;
    const auto deadline = Clock::now() + seconds(timeout_s);
    for (;;) {
      for (Child* c : reap()) exited.push_back(c);
      if (on_poll) on_poll();
      if (running_count(which) == 0 || Clock::now() >= deadline) break;
      if (stop != nullptr && stop->load()) break;
      std::this_thread::sleep_for(kPollInterval);
    }
    return exited;
  }

  /// SIGTERM to the selected running children, `grace_s` to exit, then SIGKILL and a blocking
  /// reap. `report` (if set) gets a line for every child that needed SIGKILL.
  void terminate(const ChildFilter& which, double grace_s,
                 const std::function<void(const std::string&)>& report) {
    send(SIGTERM, which);
    wait(which, grace_s, nullptr, {});
    for (Child& c : children_) {
      if (!c.running || !which(c)) continue;
      if (report) report(c.label() + " still running " + shortest(grace_s) + " s after SIGTERM: sending SIGKILL");
      ::kill(c.pid, SIGKILL);
    }
    for (Child& c : children_) {
      if (!c.running || !which(c)) continue;
      int st = 0;
      pid_t r;
      while ((r = ::waitpid(c.pid, &st, 0)) < 0 && errno == EINTR) {
      }
      c.running = false;
      c.status = r == c.pid ? st : 0;
    }
  }

  const std::deque<Child>& all() const { return children_; }

 private:
  double destructor_grace_s_;
  std::deque<Child> children_;  // a deque: references stay valid as children are added
};

/// Restores SIGCHLD's disposition on scope exit. SIGCHLD at SIG_IGN (which a parent can
/// hand down across exec) would make the kernel reap our children before waitpid sees them.
class DefaultSigchld {
 public:
  DefaultSigchld() {
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    ::sigaction(SIGCHLD, &dfl, &old_);
  }
  ~DefaultSigchld() { ::sigaction(SIGCHLD, &old_, nullptr); }
  DefaultSigchld(const DefaultSigchld&) = delete;
  DefaultSigchld& operator=(const DefaultSigchld&) = delete;

 private:
  struct sigaction old_ {};
};

bool is_executable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

void report_line(const std::string& line) { std::cerr << line << "\n"; }

/// An agent that ended while the sim was still running.
void report_agent_death(const Child& c, const LaunchOptions& o) {
  if (WIFEXITED(c.status) && WEXITSTATUS(c.status) == kAgentExitDuplicateId) {
    std::cerr << c.label() << " refused to start: an agent with id " << c.uav_id
              << " is already live on domain " << o.domain
              << " (another swarm on this domain? try --domain); see " << c.log.string() << "\n";
    return;
  }
  std::cerr << c.label() << " died: " << describe_status(c.status) << " (see " << c.log.string()
            << ")\n";
}

int stop_everything(Children& children, const LaunchTimeouts& t) {
  std::cerr << "interrupted: stopping " << children.running_count(kAll) << " process(es)\n";
  children.terminate(kAll, t.stop_grace_s, report_line);
  return kExitInterrupted;
}

int run(const LaunchOptions& o, const std::atomic<bool>& stop, const std::vector<int>& uav_ids,
        const LaunchTimeouts& t) {
  const fs::path bin_dir = o.bin_dir.empty() ? fs::path(find_process_bin_dir()) : fs::path(o.bin_dir);
  const fs::path sim_exe = bin_dir / kSimName;
  const fs::path agent_exe = bin_dir / kAgentName;
  for (const fs::path& exe : {sim_exe, agent_exe}) {
    if (!is_executable(exe)) {
      std::cerr << "error: " << exe.filename().string() << " not found in " << bin_dir.string()
                << " (build it: cmake --build <build dir> --target swarm-sim swarm-agent; "
                   "SWARM_BIN_DIR overrides the folder; --in-process runs without it)\n";
      return kExitFailure;
    }
  }
  if (o.out_dir.empty()) throw std::invalid_argument("launch_swarm: no output folder");

  const fs::path out = fs::absolute(o.out_dir);
  const fs::path logs = out / "logs";
  std::error_code ec;
  fs::create_directories(logs, ec);
  if (ec) {
    std::cerr << "error: cannot create " << logs.string() << ": " << ec.message() << "\n";
    return kExitFailure;
  }
  // Nothing of an earlier run may pass for this one's (the sim removes its own outputs too).
  fs::remove(out / "summary.json", ec);
  fs::remove(out / "trajectory.csv", ec);
  for (const auto& entry : fs::directory_iterator(logs, ec)) {
    const std::string f = entry.path().filename().string();
    if (f == "sim.log" || (f.starts_with("agent_") && f.ends_with(".log"))) fs::remove(entry.path(), ec);
  }

  std::vector<std::string> common = o.transport_args;  // --domain included
  // Default join timeout: the processes' 30 s, or 3 s per UAV for large swarms (measured on
  // 2 cores: all matched after 23-43 s at N = 60 and 119 s at N = 100).
  const double join_timeout_s =
      o.join_timeout_s > 0 ? o.join_timeout_s : default_join_timeout_s(uav_ids.size());
  common.push_back("--join-timeout");
  common.push_back(shortest(join_timeout_s));
  std::vector<std::string> sim_args = {o.scenario};
  for (const std::string& s : o.sets) {
    sim_args.push_back("--set");
    sim_args.push_back(s);
  }
  sim_args.insert(sim_args.end(), {"--out", out.string(), "--every", std::to_string(o.every),
                                   "--mode", o.mode});
  sim_args.insert(sim_args.end(), common.begin(), common.end());
  if (o.max_rate > 0) sim_args.insert(sim_args.end(), {"--max-rate", shortest(o.max_rate)});
  if (o.quiet) sim_args.push_back("--quiet");

  const DefaultSigchld sigchld;
  Children children(t.stop_grace_s);
  const fs::path sim_log = logs / "sim.log";
  pid_t sim_pid = -1;
  try {
    sim_pid = children.spawn("sim", -1, sim_exe.string(), sim_args, sim_log).pid;
    for (int id : uav_ids) {
      if (stop.load()) return stop_everything(children, t);
      std::vector<std::string> agent_args = {"--id", std::to_string(id)};
      agent_args.insert(agent_args.end(), common.begin(), common.end());
      children.spawn("agent " + std::to_string(id), id, agent_exe.string(), agent_args,
                     logs / ("agent_" + std::to_string(id) + ".log"));
    }
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << "\n";
    if (children.running_count(kAll) > 0) {
      std::cerr << "stopping the " << children.running_count(kAll) << " process(es) already started\n";
      children.terminate(kAll, t.term_grace_s, report_line);
    }
    return kExitFailure;
  }
  if (!o.quiet) {
    std::cerr << "started sim (pid " << sim_pid << ") and " << uav_ids.size() << " agent"
              << (uav_ids.size() == 1 ? "" : "s") << " on domain " << o.domain << ", logs in "
              << logs.string() << "\n";
  }

  LogRelay relay(sim_log, !o.quiet);

  // While the sim runs: report agents that die, go on.
  const Child* sim_done = nullptr;
  while (sim_done == nullptr) {
    if (stop.load()) return stop_everything(children, t);
    relay.poll();
    for (const Child* c : children.reap()) {
      if (c->is_sim()) {
        sim_done = c;
      } else if (!exited_ok(c->status)) {
        report_agent_death(*c, o);
      }
    }
    if (sim_done == nullptr) std::this_thread::sleep_for(kPollInterval);
  }
  relay.finish();
  const int sim_status = sim_done->status;

  if (WIFSIGNALED(sim_status)) {
    std::cerr << "error: swarm-sim (pid " << sim_pid << ") " << describe_status(sim_status)
              << "; stopping the agents\n";
    children.terminate(kAgents, t.term_grace_s, report_line);
    print_log_tail(sim_log);
    return kExitFailure;
  }

  // The sim has exited: agents leave on their own once it announced the end.
  children.wait(kAgents, t.agents_exit_after_sim_s, &stop, {});
  if (stop.load() && children.running_count(kAll) > 0) return stop_everything(children, t);
  for (const Child& c : children.all()) {
    if (c.running) {
      std::cerr << c.label() << " still running " << shortest(t.agents_exit_after_sim_s)
                << " s after the sim exited: sending SIGTERM\n";
    }
  }
  children.terminate(kAgents, t.term_grace_s, report_line);

  const int sim_code = WEXITSTATUS(sim_status);
  if (sim_code != 0) {
    if (sim_code == kExitInterrupted) {
      std::cerr << "swarm-sim (pid " << sim_pid << ") was interrupted; see " << sim_log.string() << "\n";
    } else {
      std::cerr << "error: swarm-sim (pid " << sim_pid << ") exited with status " << sim_code << "\n";
      print_log_tail(sim_log);
    }
    return sim_code;
  }

  std::string bad_agents;
  for (const Child& c : children.all()) {
    if (c.is_sim() || exited_ok(c.status)) continue;
    bad_agents += (bad_agents.empty() ? "" : ", ") + std::to_string(c.uav_id) + " (" +
                  describe_status(c.status) + ")";
  }
  if (!bad_agents.empty()) {
    std::cerr << "warning: agents that did not exit 0: " << bad_agents << "; logs in "
              << logs.string() << "\n";
  }

  const fs::path summary_path = out / "summary.json";
  nlohmann::json summary;
  try {
    std::ifstream in(summary_path);
    if (!in) throw std::runtime_error("missing");
    summary = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    std::cerr << "error: swarm-sim exited 0 but " << summary_path.string()
              << " cannot be read (" << e.what() << ")\n";
    print_log_tail(sim_log);
    return kExitFailure;
  }
  if (!o.quiet) {
    try {
      print_summary(summary, out);
    } catch (const std::exception& e) {
      std::cerr << "error: " << summary_path.string() << " is malformed: " << e.what() << "\n";
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace

double default_join_timeout_s(std::size_t num_uavs) {
  return std::max(30.0, 3.0 * static_cast<double>(num_uavs));
}

std::string find_process_bin_dir() {
  if (const char* env = std::getenv("SWARM_BIN_DIR"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return ".";
  return self.parent_path().string();
}

int launch_swarm(const LaunchOptions& options, const std::atomic<bool>& stop, std::vector<int> uav_ids,
                 const LaunchTimeouts& timeouts) {
  try {
    return run(options, stop, uav_ids, timeouts);  // every child is reaped before this returns
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace swarm::cli
