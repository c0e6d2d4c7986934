#pragma once
// swarm-sim: the shared plant of a distributed swarm. It publishes the scenario, runs the
// tick protocol (docs/protocol.md) with one agent process per UAV, integrates every
// vehicle with the controls it receives (the same Plant as the in-process simulator) and
// records trajectory.csv and summary.json exactly as `swarm run --in-process` does.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/exit_code.hpp"
#include "middleware/qos_sizing.hpp"        // RunMode
#include "middleware/transport_options.hpp"
#include "common/scenario.hpp"

namespace swarm::middleware {

struct SimOptions {
  std::string scenario;                ///< file or builtin name
  std::vector<ParamOverride> sets;
  std::string out_dir;                 ///< empty: out/<scenario name>
  std::int64_t every = 1;
  RunMode mode = RunMode::kLockstep;
  TransportOptions transport;
  double join_timeout_s = 30.0;        ///< [s] every agent must be READY by then
  double stall_timeout_s = 30.0;       ///< [s] a lockstep tick with live agents but no progress
                                       ///< (tick 0: at least join_timeout_s)
  double max_rate = 0.0;               ///< [ticks/s] lockstep: tick k starts no earlier than
                                       ///< k / max_rate s after tick 0 (0 = no cap)
  std::uint64_t run_id = 0;            ///< 0: random; else this run id (`swarm run` chooses it
                                       ///< and tells the agents: docs/trust.md)
  bool quiet = false;
  int progress_fd = -1;                ///< >= 0: JSON-lines progress here (sim/progress.hpp)
};

class SwarmSimApp {
 public:
  explicit SwarmSimApp(SimOptions options);
  ~SwarmSimApp();
  /// Runs the whole scenario; returns a swarm::ExitCode: kExitOk, kExitBadInput (scenario),
  /// kExitFailure (DDS, outputs, agents missing at the join timeout, a stalled tick),
  /// kExitInterrupted (stop()). Logs with spdlog (a logger "sim" whose lines carry
  /// "[swarm-sim]"); progress lines to stderr.
  int run();
  /// Async-signal-safe request to stop (the run then ends with kExitInterrupted, no outputs).
  void stop() { stop_.store(true); }

 private:
  struct Impl;
  SimOptions options_;
  std::atomic<bool> stop_{false};
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::middleware
