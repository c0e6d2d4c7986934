#pragma once
// The live view's state of one running swarm (docs/viewer.md "Live view"): the telemetry
// samples received so far as page frames, thread-safe, with no DDS and no HTTP here
// (tools/swarm/watch.cpp feeds it from the topic, viewer/live_server.hpp serves it).
//
// Frames: every accepted sample is a frame (positions rounded to cm, target ids, the minimum
// separation of the sample's active bodies, the targets evaluated from the scenario at t).
// At most plan_frames(num_steps, N, options).frames are held (the replay's rule, so the page
// stays as usable as a replay); when one more arrives, every second frame is dropped (the
// first and the newest stay), so the frames span the whole run at a coarser step. Every frame
// has a sequence number (1, 2, ...; never reused) that clients poll from.
// Events (lost, rejoined, fault_*, failsafe_entered / failsafe_left, as in summary.json) are
// status changes between consecutive samples; UAVs not active in the first sample get their
// status as an event at its time.

#include <cstdint>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/scenario.hpp"
#include "common/vehicle_state.hpp"
#include "viewer/replay.hpp"

namespace swarm::viewer {

/// One UAV of a telemetry sample.
struct LiveUav {
  int id = 0;
  double x = 0, y = 0, z = 0, theta = 0;  ///< [m], [rad] body position and heading
  double gamma_x = 0, gamma_y = 0;         ///< [m] footprint
  int target_index = -1;                   ///< target INDEX (-1 centroid)
  VehicleStatus status = VehicleStatus::kActive;
  bool failsafe = false;
};

/// One telemetry sample: every UAV of the scenario at tick `tick`.
struct LiveSample {
  std::uint64_t run_id = 0;
  std::int64_t tick = 0;
  std::vector<LiveUav> uavs;
};

/// Where the run is, as the watcher sees it.
enum class LivePhase { kGathering, kRunning, kFinished, kSimGone };
const char* to_string(LivePhase phase);

class LiveRun {
 public:
  /// `mode`: "lockstep" | "realtime" (shown on the page).
  LiveRun(Scenario scenario, std::uint64_t run_id, std::string mode, int domain,
          const ReplayOptions& options = {});

  /// Adds a sample. Returns false (and ignores it) if it is of another run, not after the
  /// newest tick held, beyond the run's last tick, or its UAVs are not the scenario's (ids in
  /// order). Thread-safe.
  bool add(const LiveSample& sample);
  /// Thread-safe. A finished or gone run stays so (kSimGone after kFinished is ignored).
  void set_phase(LivePhase phase);

  /// The page (viewer/page/, live mode) with every frame held. Thread-safe.
  std::string page() const;
  /// The poll answer: frames with sequence > after_seq, events from index after_events on,
  /// and the status (JSON, docs/viewer.md "Live view"). Thread-safe.
  std::string poll_json(std::int64_t after_seq, std::int64_t after_events) const;

  std::uint64_t run_id() const { return run_id_; }
  const Scenario& scenario() const { return scenario_; }
  std::int64_t samples() const;        ///< accepted so far
  std::int64_t newest_tick() const;    ///< -1 before the first
  std::size_t frames_held() const;
  LivePhase phase() const;

 private:
  struct Frame {
    std::int64_t seq = 0, tick = 0;
    std::vector<std::int32_t> positions;  ///< N x kValuesPerUav [cm]
    std::vector<std::int32_t> targets;    ///< (T + 1) x 2 [cm]
    std::vector<int> assigned;            ///< N target ids
    double min_sep = 0;                   ///< [m], +inf when < 2 active
  };
  Frame make_frame(const LiveSample& sample);
  void note_events(const LiveSample& sample);
  nlohmann::json frames_json(std::int64_t after_seq) const;  // caller holds m_
  nlohmann::json status_json() const;                       // caller holds m_

  const Scenario scenario_;
  const std::uint64_t run_id_;
  const std::string mode_;
  const int domain_;
  const ReplayOptions options_;
  const std::size_t max_frames_;
  mutable std::mutex m_;
  std::vector<Frame> frames_;
  std::vector<VehicleStatus> last_status_;
  std::vector<char> last_failsafe_;
  nlohmann::json events_ = nlohmann::json::array();
  std::int64_t next_seq_ = 1, samples_ = 0, newest_tick_ = -1;
  LivePhase phase_ = LivePhase::kGathering;
  std::vector<std::size_t> order_;  // scratch of min_separation
};

}  // namespace swarm::viewer
