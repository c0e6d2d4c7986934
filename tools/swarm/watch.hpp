#pragma once
// `swarm watch` and `swarm run --view` (docs/viewer.md "Live view"): a monitor of a running
// swarm. A DDS participant of its own (loopback only by default, like every participant:
// the transport flags of the swarm apply) reads swarm/scenario_info, swarm/run_status and
// swarm/telemetry and feeds a viewer::LiveRun, which a viewer::LiveServer serves on
// http://127.0.0.1:PORT/. It follows the first run it sees on the domain. It only reads:
// nothing it does (or a browser does) reaches the sim except DDS discovery of its readers.

#include <atomic>
#include <memory>
#include <string>

#include "middleware/transport_options.hpp"
#include "viewer/live_run.hpp"

namespace swarm::cli {

struct WatchOptions {
  middleware::TransportOptions transport;  ///< the swarm's --domain and --dds-* flags
  int port = 0;                            ///< 0 = a free port
  double wait_s = 10.0;                    ///< [s] for a swarm to show up (swarm watch)
  double linger_s = -1.0;                  ///< [s] served after the run ends; < 0 = until stopped
  bool quiet = false;
};

/// A running monitor: the server listens from construction on; the DDS side follows.
class Watcher {
 public:
  /// Binds the port (throws viewer::PortError), then creates the participant and its
  /// readers (throws middleware::TransportError or std::runtime_error).
  explicit Watcher(const WatchOptions& options);
  ~Watcher();
  Watcher(const Watcher&) = delete;
  Watcher& operator=(const Watcher&) = delete;

  std::string url() const;
  /// The run being watched (nullptr until its ScenarioInfo arrived). Thread-safe.
  std::shared_ptr<const viewer::LiveRun> run() const;
  /// Waits until a run is seen, `timeout_s` passes or `stop` is set; returns run().
  std::shared_ptr<const viewer::LiveRun> wait_for_run(double timeout_s, const std::atomic<bool>& stop) const;
  /// Whether the watched run has finished or its sim has gone.
  bool run_over() const;
  /// Requests the server has answered.
  std::int64_t requests() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// `swarm watch`: exit 0 when stopped (Ctrl-C / SIGTERM) or, with linger_s >= 0, that long
/// after the run ended; 2 on a bad port (in use) or transport options; 1 if no swarm shows
/// up on the domain within wait_s, or on a DDS failure.
int watch_command(const WatchOptions& options, const std::atomic<bool>& stop);

}  // namespace swarm::cli
