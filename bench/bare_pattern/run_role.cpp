// bare_pattern run: the sim and N agents as child processes of this one (swarm::process),
// every wait bounded, every child reaped; prints the sim's JSON result on stdout.
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "bench/bare_pattern/bare_pattern.hpp"
#include "common/exit_code.hpp"
#include "tools/process/process.hpp"

namespace swarm::bench::bare {
namespace {

namespace fs = std::filesystem;

struct Proc {
  std::string name;
  process::Child child;
  bool ok() const { return child.status() && child.status()->ok(); }
};

/// A temporary file, removed on destruction (when `owned`).
class TempFile {
 public:
  TempFile() = default;
  ~TempFile() {
    std::error_code ec;
    if (!path_.empty()) fs::remove(path_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  /// Creates /tmp/<stem>.XXXXXX; throws std::runtime_error.
  const std::string& create(const std::string& stem) {
    std::string tmpl = "/tmp/" + stem + ".XXXXXX";
    const int fd = ::mkstemp(tmpl.data());
    if (fd < 0) throw std::runtime_error(std::string("mkstemp: ") + std::strerror(errno));
    ::close(fd);
    path_ = tmpl;
    return path_;
  }

 private:
  std::string path_;
};

/// Writes the schedule of --scenario where the children read it: the log folder or a temp file.
void write_schedule(Options& o, TempFile& temp) {
  o.schedule_file = o.log_dir.empty() ? temp.create("bare_pattern_schedule")
                                      : (fs::path(o.log_dir) / "pose_schedule.txt").string();
  std::ofstream out(o.schedule_file, std::ios::trunc);
  write_pose_schedule(*o.schedule, out);
  out.close();
  if (!out) throw std::runtime_error("cannot write " + o.schedule_file);
}

/// Until the sim exits (or g_stop / the run timeout); agents that end early are told.
/// Returns kExitOk, kExitFailure (timeout) or kExitInterrupted.
int supervise(std::deque<Proc>& procs, double run_timeout_s) {
  const auto start = Clock::now();
  Proc& sim = procs.front();
  while (sim.child.running()) {
    if (g_stop.load()) return kExitInterrupted;
    if (seconds_since(start) > run_timeout_s) {
      std::fprintf(stderr, "bare_pattern: the sim did not finish within %.0f s: stopping\n", run_timeout_s);
      return kExitFailure;
    }
    // An agent that dies during the ticks stalls the sim, which then fails (stall timeout);
    // one that dies after the last tick (seen: Fast DDS 2.9.1 aborting while participants
    // leave) leaves the figures intact. So only the sim's outcome decides; deaths are told.
    for (Proc& p : procs) {
      if (&p == &sim || !p.child.running() || !p.child.poll() || p.ok()) continue;
      std::fprintf(stderr, "bare_pattern: %s (pid %d) ended while the sim runs: %s\n", p.name.c_str(),
                   p.child.pid(), p.child.status()->describe().c_str());
    }
    sim.child.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // The agents leave on the final TickInfo.
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < deadline && std::any_of(procs.begin(), procs.end(), [](Proc& p) {
           return p.child.running() && !p.child.poll();
         })) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return kExitOk;
}

void stop_all(std::deque<Proc>& procs, double grace_s) {
  std::vector<process::Child*> children;
  for (Proc& p : procs) children.push_back(&p.child);
  process::terminate_all(children, process::Seconds(grace_s));
}

/// The outcome once every child is reaped: the sim decides; agents failing after a
/// successful sim are a warning.
int outcome(const std::deque<Proc>& procs, int rc) {
  const bool sim_ok = procs.front().ok();
  int late_failures = 0;
  for (const Proc& p : procs) {
    if (p.ok()) continue;
    std::fprintf(stderr, "bare_pattern: %s (pid %d): %s\n", p.name.c_str(), p.child.pid(),
                 p.child.status()->describe().c_str());
    if (&p == &procs.front() || !sim_ok) {
      rc = kExitFailure;
    } else {
      ++late_failures;
    }
  }
  if (late_failures > 0 && rc == kExitOk) {
    // Every tick was done (the sim completed them all): the figures stand. Seen here: Fast DDS
    // 2.9.1 aborting in PDP::check_remote_participant_liveliness while participants leave.
    std::fprintf(stderr,
                 "bare_pattern: warning: %d agent(s) failed after the sim had completed every tick "
                 "(see their logs)\n",
                 late_failures);
  }
  return rc;
}

}  // namespace

int run_all(Options o) {
  std::error_code ec;
  const std::string exe = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) {
    std::fprintf(stderr, "bare_pattern: cannot find its own executable: %s\n", ec.message().c_str());
    return kExitFailure;
  }
  TempFile temp_json, temp_schedule;
  const process::DefaultSigchld sigchld;
  std::deque<Proc> procs;
  std::string json = o.json_file;
  try {
    if (json.empty()) json = temp_json.create("bare_pattern");
    if (!o.log_dir.empty()) fs::create_directories(o.log_dir);
    if (o.schedule) write_schedule(o, temp_schedule);
    // A child's log: in the log folder; without one the agents' go to /dev/null and the sim's
    // to our stderr (its lines are few).
    auto log_of = [&](const std::string& name) {
      return o.log_dir.empty() ? fs::path(name == "sim" ? "" : "/dev/null")
                               : fs::path(o.log_dir) / (name + ".log");
    };
    const auto common = child_args(o);
    process::SpawnOptions sim{.argv = {exe, "sim"}, .log = log_of("sim")};
    sim.argv.insert(sim.argv.end(), common.begin(), common.end());
    sim.argv.insert(sim.argv.end(), {"--json", json});
    procs.push_back({"sim", process::Child::spawn(sim)});
    for (int id = 1; id <= o.n; ++id) {
      process::SpawnOptions agent{.argv = {exe, "agent", "--id", std::to_string(id)},
                                  .log = log_of("agent_" + std::to_string(id))};
      agent.argv.insert(agent.argv.end(), common.begin(), common.end());
      procs.push_back({"agent " + std::to_string(id), process::Child::spawn(agent)});
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bare_pattern: %s\n", e.what());
    stop_all(procs, 2.0);
    return kExitFailure;
  }
  std::fprintf(stderr, "bare_pattern: sim (pid %d) and %d agents on domain %u, %lld ticks\n",
               procs.front().child.pid(), o.n, o.transport.domain_id, o.ticks);
  int rc = supervise(procs, o.run_timeout_s);
  stop_all(procs, 3.0);
  if (rc == kExitInterrupted) return rc;
  rc = outcome(procs, rc);
  if (rc != kExitOk) return rc;
  std::ifstream in(json);
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().empty()) {
    std::fprintf(stderr, "bare_pattern: the sim wrote no result to %s\n", json.c_str());
    return kExitFailure;
  }
  std::fputs(text.str().c_str(), stdout);
  return kExitOk;
}

}  // namespace swarm::bench::bare
