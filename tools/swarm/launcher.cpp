#include "tools/swarm/launcher.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "common/exit_code.hpp"
#include "middleware/run_id.hpp"
#include "sim/progress.hpp"
#include "tools/process/process.hpp"
#include "tools/swarm/commands.hpp"
#include "tools/swarm/log.hpp"

namespace swarm::cli {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kPollInterval = std::chrono::milliseconds(20);
constexpr const char* kSimName = "swarm-sim";
constexpr const char* kAgentName = "swarm-agent";
constexpr std::size_t kSimLogTailLines = 10;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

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

void print_log_tail(const fs::path& log_file) {
  const std::vector<std::string> lines = last_lines(log_file, kSimLogTailLines);
  if (lines.empty()) {
    log().info("  ({} is empty)", log_file.string());
    return;
  }
  log().info("last lines of {}:", log_file.string());
  for (const std::string& line : lines) log().info("  | {}", line);
}

/// A file descriptor, closed on destruction.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

/// Reads the sim's progress events (sim/progress.hpp) from the read end of its pipe and,
/// unless quiet, shows them on stderr. Always drains the pipe, so the sim never blocks.
class ProgressRelay {
 public:
  ProgressRelay(int fd, bool quiet) : fd_(fd), quiet_(quiet) {}

  void poll() {
    if (fd_.get() < 0) return;
    char buf[4096];
    for (;;) {
      const ssize_t got = ::read(fd_.get(), buf, sizeof buf);
      if (got < 0 && errno == EINTR) continue;
      if (got == 0) fd_.reset();  // the sim has closed it (exited)
      if (got <= 0) break;
      partial_.append(buf, static_cast<std::size_t>(got));
      std::size_t pos = 0;
      for (std::size_t nl; (nl = partial_.find('\n', pos)) != std::string::npos; pos = nl + 1) {
        show(std::string_view(partial_).substr(pos, nl - pos));
      }
      partial_.erase(0, pos);
      if (partial_.size() > 64 * 1024) partial_.clear();  // no newline in sight: drop it
    }
  }

 private:
  void show(std::string_view line) {
    const std::optional<ProgressEvent> e = parse_progress_line(line);
    if (!e || quiet_) return;
    if (e->event == "tick") {
      log().info("[swarm-sim] t = {:.2f} / {:.2f} s, tick {} / {}, {:.0f} ticks/s", e->t, e->t_end, e->tick,
                 e->ticks, e->ticks_per_s);
    } else if (e->event == "warning") {
      log().warn("[swarm-sim] {}", e->message);
    } else if (e->event == "all_joined") {
      log().info("[swarm-sim] all {} agents joined in {:.2f} s", e->agents, e->join_s);
    } else if (e->event == "finished") {
      log().info("[swarm-sim] done: {} ticks in {:.2f} s ({:.0f} ticks/s)", e->ticks, e->wall_s,
                 e->ticks_per_s);
    }
  }
  Fd fd_;
  bool quiet_;
  std::string partial_;
};

/// One process of the swarm.
struct Proc {
  std::string name;  ///< "sim" or "agent <id>"
  int uav_id = -1;   ///< -1 for the sim
  fs::path log_file;
  process::Child child;
  bool is_sim() const { return uav_id < 0; }
  std::string label() const { return name + " (pid " + std::to_string(child.pid()) + ")"; }
  bool ok() const { return child.status() && child.status()->ok(); }
  std::string describe() const { return child.status() ? child.status()->describe() : "running"; }
};

using ProcFilter = std::function<bool(const Proc&)>;
const ProcFilter kAll = [](const Proc&) { return true; };
const ProcFilter kAgents = [](const Proc& p) { return !p.is_sim(); };

void report_sigkill(const Proc& p, double grace_s) {
  log().info("{} still running {} s after SIGTERM: sending SIGKILL", p.label(), shortest(grace_s));
}

/// The spawned processes: signalled only by their own PID (swarm::process), every one of
/// them reaped, at the latest in the destructor (SIGTERM, then SIGKILL).
class Swarm {
 public:
  explicit Swarm(double destructor_grace_s) : destructor_grace_s_(destructor_grace_s) {}
  Swarm(const Swarm&) = delete;
  Swarm& operator=(const Swarm&) = delete;
  ~Swarm() {
    try {
      if (running_count(kAll) == 0) return;
      log().info("stopping {} process(es)", running_count(kAll));
      terminate(kAll, destructor_grace_s_, false);
    } catch (...) {
      // Nothing may throw here: the Child destructors SIGKILL and reap what still runs.
    }
  }

  /// Starts `exe args...` with stdout + stderr into `log_file`; `pass_fd` stays open in it.
  /// Throws process::SpawnError.
  Proc& spawn(std::string name, int uav_id, const fs::path& exe, const std::vector<std::string>& args,
              const fs::path& log_file, int pass_fd = -1) {
    process::SpawnOptions o;
    o.argv.push_back(exe.string());
    o.argv.insert(o.argv.end(), args.begin(), args.end());
    o.log = log_file;
    o.pass_fd = pass_fd;
    procs_.push_back(Proc{std::move(name), uav_id, log_file, process::Child::spawn(o)});
    return procs_.back();
  }

  /// Reaps (without blocking) and returns the processes that exited since the last call.
  std::vector<const Proc*> reap() {
    std::vector<const Proc*> exited;
    for (Proc& p : procs_) {
      if (p.child.running() && p.child.poll()) exited.push_back(&p);
    }
    return exited;
  }

  std::size_t running_count(const ProcFilter& which) const {
    return static_cast<std::size_t>(std::count_if(
        procs_.begin(), procs_.end(), [&](const Proc& p) { return p.child.running() && which(p); }));
  }

  /// Polls until no selected process runs, `timeout_s` passes or `stop` becomes true.
  void wait(const ProcFilter& which, double timeout_s, const std::atomic<bool>& stop) {
    const auto deadline = Clock::now() + seconds(timeout_s);
    for (;;) {
      reap();
      if (running_count(which) == 0 || Clock::now() >= deadline || stop.load()) return;
      std::this_thread::sleep_for(kPollInterval);
    }
  }

  /// SIGTERM to the selected running processes, `grace_s` for all, then SIGKILL (reported
  /// if `report`) and a blocking reap.
  void terminate(const ProcFilter& which, double grace_s, bool report) {
    std::vector<process::Child*> selected;
    for (Proc& p : procs_) {
      if (p.child.running() && which(p)) selected.push_back(&p.child);
    }
    process::terminate_all(selected, process::Seconds(grace_s), [&](const process::Child& c) {
      if (report) report_sigkill(by_child(c), grace_s);
    });
  }

  const std::deque<Proc>& all() const { return procs_; }

 private:
  const Proc& by_child(const process::Child& c) const {
    return *std::find_if(procs_.begin(), procs_.end(), [&](const Proc& p) { return &p.child == &c; });
  }
  double destructor_grace_s_;
  std::deque<Proc> procs_;  // a deque: references stay valid as processes are added
};

/// An agent that ended while the sim was still running.
void report_agent_death(const Proc& p, const LaunchOptions& o) {
  if (p.child.status()->exited() && p.child.status()->code() == kExitDuplicateId) {
    log().info(
        "{} refused to start: an agent with id {} is already live on domain {} (another "
        "swarm on this domain? try --domain); see {}",
        p.label(), p.uav_id, o.domain, p.log_file.string());
    return;
  }
  log().info("{} died: {} (see {})", p.label(), p.describe(), p.log_file.string());
}

int stop_everything(Swarm& swarm, const LaunchTimeouts& t) {
  log().info("interrupted: stopping {} process(es)", swarm.running_count(kAll));
  swarm.terminate(kAll, t.stop_grace_s, true);
  return kExitInterrupted;
}

/// Prepares OUT/logs and removes an earlier run's outputs. Returns false (reported) on error.
bool prepare_out_dir(const fs::path& out, const fs::path& logs) {
  std::error_code ec;
  fs::create_directories(logs, ec);
  if (ec) {
    log().error("cannot create {}: {}", logs.string(), ec.message());
    return false;
  }
  // Nothing of an earlier run may pass for this one's (the sim removes its own outputs too).
  fs::remove(out / "summary.json", ec);
  fs::remove(out / "trajectory.csv", ec);
  for (const auto& entry : fs::directory_iterator(logs, ec)) {
    const std::string f = entry.path().filename().string();
    if (f == "sim.log" || (f.starts_with("agent_") && f.ends_with(".log"))) fs::remove(entry.path(), ec);
  }
  return true;
}

/// The arguments every process gets (domain, transport, join timeout, run id).
std::vector<std::string> common_args(const LaunchOptions& o, std::size_t num_uavs) {
  std::vector<std::string> common = o.transport_args;  // --domain included
  // The run id: the processes then join only this run (docs/trust.md).
  common.insert(common.end(), {"--run-id", middleware::random_run_id()});
  // Default join timeout: the processes' 30 s, or 3 s per UAV for large swarms (measured on
  // 2 cores: all matched after 23-43 s at N = 60 and 119 s at N = 100).
  const double join_timeout_s = o.join_timeout_s > 0 ? o.join_timeout_s : default_join_timeout_s(num_uavs);
  common.push_back("--join-timeout");
  common.push_back(shortest(join_timeout_s));
  return common;
}

std::vector<std::string> sim_args(const LaunchOptions& o, const fs::path& out,
                                  const std::vector<std::string>& common, int progress_fd) {
  std::vector<std::string> args = {o.scenario};
  for (const std::string& s : o.sets) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), {"--out", out.string(), "--every", std::to_string(o.every), "--mode", o.mode});
  args.insert(args.end(), common.begin(), common.end());
  if (o.max_rate > 0) args.insert(args.end(), {"--max-rate", shortest(o.max_rate)});
  if (o.quiet) args.push_back("--quiet");
  args.insert(args.end(), {"--progress-fd", std::to_string(progress_fd)});
  return args;
}

/// After a successful sim: warns about agents that did not exit 0, reads and prints the summary.
int conclude(const Swarm& swarm, const LaunchOptions& o, const fs::path& out, const fs::path& sim_log) {
  std::string bad_agents;
  for (const Proc& p : swarm.all()) {
    if (p.is_sim() || p.ok()) continue;
    bad_agents += (bad_agents.empty() ? "" : ", ") + std::to_string(p.uav_id) + " (" + p.describe() + ")";
  }
  if (!bad_agents.empty()) {
    log().warn("agents that did not exit 0: {}; logs in {}", bad_agents, (out / "logs").string());
  }
  const fs::path summary_path = out / "summary.json";
  nlohmann::json summary;
  try {
    std::ifstream in(summary_path);
    if (!in) throw std::runtime_error("missing");
    summary = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    log().error("swarm-sim exited 0 but {} cannot be read ({})", summary_path.string(), e.what());
    print_log_tail(sim_log);
    return kExitFailure;
  }
  if (!o.quiet) {
    try {
      print_summary(summary, out);
    } catch (const std::exception& e) {
      log().error("{} is malformed: {}", summary_path.string(), e.what());
      return kExitFailure;
    }
  }
  return kExitOk;
}

int run(const LaunchOptions& o, const std::atomic<bool>& stop, const std::vector<int>& uav_ids,
        const LaunchTimeouts& t) {
  const fs::path bin_dir = o.bin_dir.empty() ? fs::path(find_process_bin_dir()) : fs::path(o.bin_dir);
  const fs::path sim_exe = bin_dir / kSimName;
  const fs::path agent_exe = bin_dir / kAgentName;
  for (const fs::path& exe : {sim_exe, agent_exe}) {
    if (!process::is_executable(exe)) {
      log().error(
          "{} not found in {} (build it: cmake --build <build dir> --target swarm-sim "
          "swarm-agent; SWARM_BIN_DIR overrides the folder; --in-process runs without it)",
          exe.filename().string(), bin_dir.string());
      return kExitFailure;
    }
  }
  if (o.out_dir.empty()) throw std::invalid_argument("launch_swarm: no output folder");
  const fs::path out = fs::absolute(o.out_dir);
  const fs::path logs = out / "logs";
  if (!prepare_out_dir(out, logs)) return kExitFailure;
  const std::vector<std::string> common = common_args(o, uav_ids.size());

  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
    log().error("cannot create the progress pipe: {}", errno_text(errno));
    return kExitFailure;
  }
  Fd progress_write(pipe_fds[1]);
  ::fcntl(pipe_fds[0], F_SETFL, O_NONBLOCK);
  ProgressRelay relay(pipe_fds[0], o.quiet);

  const process::DefaultSigchld sigchld;
  Swarm swarm(t.stop_grace_s);
  const fs::path sim_log = logs / "sim.log";
  pid_t sim_pid = -1;
  try {
    sim_pid = swarm
                  .spawn("sim", -1, sim_exe, sim_args(o, out, common, progress_write.get()), sim_log,
                         progress_write.get())
                  .child.pid();
    progress_write.reset();  // the sim holds the write end now: EOF once it exits
    for (int id : uav_ids) {
      if (stop.load()) return stop_everything(swarm, t);
      std::vector<std::string> agent_args = {"--id", std::to_string(id)};
      agent_args.insert(agent_args.end(), common.begin(), common.end());
      swarm.spawn("agent " + std::to_string(id), id, agent_exe, agent_args,
                  logs / ("agent_" + std::to_string(id) + ".log"));
    }
  } catch (const process::SpawnError& e) {
    log().error("{}", e.what());
    if (swarm.running_count(kAll) > 0) {
      log().info("stopping the {} process(es) already started", swarm.running_count(kAll));
      swarm.terminate(kAll, t.term_grace_s, true);
    }
    return kExitFailure;
  }
  if (!o.quiet) {
    log().info("started sim (pid {}) and {} agent{} on domain {}, logs in {}", sim_pid, uav_ids.size(),
               uav_ids.size() == 1 ? "" : "s", o.domain, logs.string());
  }

  // While the sim runs: relay its progress, report agents that die, go on.
  const Proc* sim_done = nullptr;
  while (sim_done == nullptr) {
    if (stop.load()) return stop_everything(swarm, t);
    relay.poll();
    for (const Proc* p : swarm.reap()) {
      if (p->is_sim()) {
        sim_done = p;
      } else if (!p->ok()) {
        report_agent_death(*p, o);
      }
    }
    if (sim_done == nullptr) std::this_thread::sleep_for(kPollInterval);
  }
  relay.poll();  // what the sim wrote last
  const process::ExitStatus sim_status = *sim_done->child.status();

  if (sim_status.signaled()) {
    log().error("swarm-sim (pid {}) {}; stopping the agents", sim_pid, sim_status.describe());
    swarm.terminate(kAgents, t.term_grace_s, true);
    print_log_tail(sim_log);
    return kExitFailure;
  }

  // The sim has exited: agents leave on their own once it announced the end.
  swarm.wait(kAgents, t.agents_exit_after_sim_s, stop);
  if (stop.load() && swarm.running_count(kAll) > 0) return stop_everything(swarm, t);
  for (const Proc& p : swarm.all()) {
    if (p.child.running()) {
      log().info("{} still running {} s after the sim exited: sending SIGTERM", p.label(),
                 shortest(t.agents_exit_after_sim_s));
    }
  }
  swarm.terminate(kAgents, t.term_grace_s, true);

  if (!sim_status.ok()) {
    if (sim_status.code() == kExitInterrupted) {
      log().info("swarm-sim (pid {}) was interrupted; see {}", sim_pid, sim_log.string());
    } else {
      log().error("swarm-sim (pid {}) exited with status {}", sim_pid, sim_status.code());
      print_log_tail(sim_log);
    }
    return sim_status.code();
  }
  return conclude(swarm, o, out, sim_log);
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
    log().error("{}", e.what());
    return kExitFailure;
  }
}

}  // namespace swarm::cli
