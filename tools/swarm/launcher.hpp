#pragma once
// The local launcher behind `swarm run` (without --in-process): spawns one `swarm-sim` and
// one `swarm-agent` per UAV on this host, supervises them and reaps every one of them.
//
//   OUT/logs/sim.log, OUT/logs/agent_<id>.log   stdout + stderr of each process
//   OUT/trajectory.csv, OUT/summary.json        written by swarm-sim
//
// Processes are found next to the running `swarm` executable, or in $SWARM_BIN_DIR.
// Children are signalled only by their own PID, never by name or process group. They get
// SIGINT/SIGTERM at their default disposition, an empty signal mask, stdin on /dev/null, and
// PR_SET_PDEATHSIG(SIGTERM), so even a SIGKILLed launcher leaves no orphan behind (Linux
// ties that to the forking THREAD: call launch_swarm from a thread that outlives the run,
// e.g. main's). Agents must exit on their own within 5 s of the sim (see launch_swarm).

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace swarm::cli {

struct LaunchOptions {
  std::string scenario;                     ///< path or builtin name, passed to swarm-sim as is
  std::vector<std::string> sets;            ///< --set key=value, forwarded to swarm-sim
  std::string out_dir;                      ///< run folder (required)
  std::int64_t every = 1;                   ///< --every K, forwarded to swarm-sim
  std::string mode = "lockstep";            ///< lockstep | realtime, forwarded to swarm-sim
  int domain = 0;                           ///< DDS domain (for messages; it is in transport_args)
  std::vector<std::string> transport_args;  ///< TransportOptions::to_args(), --domain first; verbatim to all
  bool quiet = false;                       ///< no progress relay, no start line, no summary
  double join_timeout_s = 0.0;              ///< > 0: --join-timeout forwarded to all; else default_join_timeout_s
  double max_rate = 0.0;                    ///< > 0: --max-rate forwarded to swarm-sim
  std::string bin_dir;                      ///< empty = find_process_bin_dir()
};

/// [s] The join timeout `swarm run` gives every process when none is asked for: 30 s, or
/// 3 s per UAV above 10 UAVs (discovery on one host grows faster than N).
double default_join_timeout_s(std::size_t num_uavs);

/// Timing of the supervision (defaults as documented in launch_swarm).
struct LaunchTimeouts {
  double agents_exit_after_sim_s = 5.0;  ///< grace for agents to exit on their own once the sim is done
  double term_grace_s = 3.0;             ///< SIGTERM -> SIGKILL, after the sim has finished
  double stop_grace_s = 5.0;             ///< SIGTERM -> SIGKILL, on Ctrl-C / SIGTERM to the launcher
};

/// $SWARM_BIN_DIR if set and non-empty, else the folder of /proc/self/exe.
std::string find_process_bin_dir();

/// Runs the swarm and returns the exit status of `swarm run`:
///   the sim's status if it exited non-zero (swarm::ExitCode: 1 failure, 2 bad input, 130
///     interrupted);
///   1 if the sim was killed by a signal (the tail of OUT/logs/sim.log is printed), if a
///     process could not be started (missing binary: nothing is started at all), or if the
///     sim exited 0 without a readable OUT/summary.json;
///   130 once `stop` becomes true (every child gets SIGTERM, then SIGKILL after 5 s);
///   0 otherwise. Agents that die while the sim runs are reported on stderr at once and the
///     run goes on (the sim records lost agents in summary.json); after a successful run a
///     warning lists every agent that did not exit 0.
/// After the sim exits, agents get 5 s to exit on their own, then SIGTERM, then SIGKILL 3 s
/// later. Every child is reaped before this returns, whatever happens (exceptions included).
/// swarm-sim gets the write end of a pipe (--progress-fd) and reports its progress there
/// (sim/progress.hpp); unless options.quiet, the launcher shows a start line, the sim's
/// progress and warnings as "[swarm-sim] ..." lines on stderr, and on success the end-of-run
/// summary read from OUT/summary.json. The logs are not read (except their tail on failure).
int launch_swarm(const LaunchOptions& options, const std::atomic<bool>& stop,
                 std::vector<int> uav_ids, const LaunchTimeouts& timeouts = {});

}  // namespace swarm::cli
