#pragma once
// bare_pattern: the lockstep tick protocol of dds-swarm as bare Fast DDS, with no computation
// — the baseline of BENCHMARKS.md "Distributed lockstep". Shared by its roles:
//   sim_role.cpp    the sim process: ticks, per-tick latency, the JSON result
//   agent_role.cpp  one agent process per UAV
//   run_role.cpp    `run`: the sim and N agents as child processes (swarm::process)
//   main.cpp        the command line
//
// The same IDL types, topic names and QoS (middleware topics) and the same loopback-only
// participants as swarm-sim / swarm-agent, and per tick the same messages in the same order:
//   sim    writes TickInfo(k) and UavState(k) of every UAV on swarm/uav_state/<id>
//   agent  on its UavState(k): writes its TargetDistances(k) row; waits for the rows of all
//          other agents; writes its Pose(k) if some agent needs it; waits for the poses of its
//          peers; writes Control(k)
//   sim    waits for every Control(k), then tick k + 1
// Joining: each agent creates its endpoints, waits until every one of them has matched all
// its remote ends, and writes AgentStatus READY; the sim starts tick 0 once all N are READY
// and its own endpoints have matched (join_s = time until all matched).
//
// Pose traffic, one of:
//   --scenario FILE (run only): that scenario's lockstep pose traffic, replayed exactly (pose
//     peers and Pose writer re-addressing tick by tick, bench/pose_schedule.hpp, passed to the
//     children as --pose-schedule); N, ticks and targets come from the scenario.
//   --pose-peers all | grid:C: every Pose to every agent; each waits for the poses of every
//     other agent (all) or of its 8 neighbours with ids laid out row by row on C columns.
// --status-mesh: an AgentStatus reader in every agent, as swarm-agent has.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "middleware/participant.hpp"
#include "bench/pose_schedule.hpp"

namespace eprosima::fastdds::dds {
class DataWriter;
class DataReader;
}  // namespace eprosima::fastdds::dds

namespace swarm::bench::bare {

namespace mw = swarm::middleware;

/// Whose poses each agent waits for without a schedule (ids 1..n).
struct PoseFanout {
  int grid_columns = 0;  ///< 0: every other agent; > 0: the 8 lattice neighbours
  std::string text = "all";
};

/// "all" | "grid:C" (C >= 1). Throws std::invalid_argument.
PoseFanout parse_fanout(const std::string& text);
/// The peers whose poses agent `id` waits for, increasing.
std::vector<int> pose_peers(const PoseFanout& f, int n, int id);
/// Whether some agent waits for the pose of `id` (then `id` writes one per tick).
bool pose_needed(const PoseFanout& f, int n, int id);

struct Options {
  int n = 3;
  int id = 0;
  long long ticks = 301;
  int targets = 4;
  std::string fanout_text = "all";
  PoseFanout fanout;
  bool status_mesh = false;
  double join_timeout_s = 120.0;
  double stall_timeout_s = 30.0;
  double run_timeout_s = 900.0;
  std::string json_file;
  std::string log_dir;
  std::string scenario;       ///< run --scenario: replay this scenario's pose traffic
  std::string schedule_file;  ///< sim / agent --pose-schedule (run writes it)
  std::optional<PoseSchedule> schedule;
  double heartbeat_period_s = 0.0;  ///< 0: as swarm, heartbeat_period_for(n)
  mw::TransportOptions transport;   ///< loopback only: --domain, --dds-shm, --dds-max-participants
};

/// The arguments a child process (sim or agent) gets from `run`.
std::vector<std::string> child_args(const Options& o);

/// Set by SIGINT / SIGTERM (main installs the handlers).
extern std::atomic<bool> g_stop;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t);

/// Waits on `cv` until `ready()`, g_stop, or `timeout_s`. Returns ready().
template <class Ready>
bool wait_until(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, double timeout_s,
                Ready ready) {
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  while (!ready()) {
    if (g_stop.load() || Clock::now() >= deadline) return false;
    cv.wait_for(lock, std::chrono::milliseconds(50));
  }
  return true;
}

/// Polls `done()` every 10 ms until it holds, g_stop, or `timeout_s`. Returns done().
template <class Done>
bool poll_until(double timeout_s, Done done) {
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  while (!done()) {
    if (g_stop.load() || Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

/// Matched remote ends of an endpoint (-1 if the status cannot be read).
int matched(eprosima::fastdds::dds::DataWriter* w);
int matched(eprosima::fastdds::dds::DataReader* r);

/// The roles; each returns a swarm::ExitCode.
int run_sim(const Options& o);
int run_agent(const Options& o);
int run_all(Options o);

}  // namespace swarm::bench::bare
