#pragma once
// The private part of SwarmSimApp (sim/swarm_sim_app.hpp): its Impl — the DDS endpoints, the
// seats and controls the listeners keep, the plant and the tick being run — shared by the two
// files that implement it: swarm_sim_app.cpp (the listeners, joining, the outputs and the
// public class) and swarm_sim_tick.cpp (the tick loop). Not installed (*_internal.hpp).

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <thread>
#include <utility>

#include "allocator/assignment_digest.hpp"
#include "common/links.hpp"
#include "common/output_folder.hpp"
#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"
#include "middleware/conversions.hpp"
#include "middleware/dds_node.hpp"
#include "middleware/liveliness_keeper.hpp"
#include "sim/control_check.hpp"
#include "sim/distributed_summary.hpp"
#include "sim/link_reports.hpp"
#include "sim/plant.hpp"
#include "sim/progress.hpp"
#include "sim/run_outputs.hpp"
#include "sim/seats.hpp"
#include "sim/swarm_guidance.hpp"
#include "sim/swarm_sim_app.hpp"
#include "sim/telemetry.hpp"

namespace swarm::middleware {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::rtps::GuidPrefix_t;

namespace detail {

inline double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

inline Clock::time_point after(Clock::time_point start, double s) {
  return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// An agent whose Control liveliness lease expired is lost only if the lease has not come
// back kLossConfirmFraction x lease after. Why: on a starved host (measured at load average
// 20-50 on 2 cores) the sim's timer noticed expiries 20-320 ms before its receive thread got
// to the pending assertions ("lost", then "alive again"), and each such false loss changes
// the run. With the 0.5 s lease of swarms <= 15 UAVs a dead agent is lost 0.5 + 0.3 = 0.8 s
// after its last assertion at most (0.65 s at least), inside the 1 s bound for
// reassigning its target; larger swarms have longer leases (liveliness_lease_for).
inline constexpr double kLossConfirmFraction = 0.6;

// The logger "sim": every line carries "[swarm-sim]" (the launcher relays such lines).
inline std::shared_ptr<spdlog::logger> make_logger() {
  auto log = std::make_shared<spdlog::logger>(
      "sim", std::make_shared<spdlog::sinks::stdout_color_sink_mt>());
  log->set_pattern("%H:%M:%S.%e %^%l%$ [swarm-sim] %v");
  log->set_level(spdlog::default_logger()->level());
  return log;
}

}  // namespace detail

struct SwarmSimApp::Impl {
  Impl(const SimOptions& o, const std::atomic<bool>& stop_flag)
      : options(o), stop(stop_flag), log(detail::make_logger()),
        progress(std::make_unique<ProgressReporter>(o.progress_fd)) {}

  const SimOptions& options;
  const std::atomic<bool>& stop;
  std::shared_ptr<spdlog::logger> log;
  std::unique_ptr<ProgressReporter> progress;  // --progress-fd (does nothing without one)

  /// A warning to the log and to the progress descriptor.
  template <class... Args>
  void warn(fmt::format_string<Args...> format, Args&&... args) {
    const std::string message = fmt::format(format, std::forward<Args>(args)...);
    log->warn("{}", message);
    progress->warning(message);
  }
  Scenario scenario;
  std::uint64_t run_id = 0;
  std::map<int, std::size_t> index_of;  // uav id -> plant index
  std::set<int> uav_ids;                // the scenario's
  double lease_s = kLivelinessLeaseS;   // [s]
  QosSizing sizing;
  std::filesystem::path out;

  // Agents and their controls (guarded by m).
  std::mutex m;
  std::condition_variable cv;
  std::optional<Seats> seats;
  std::map<int, ControlSample> controls;  // uav id -> Control of the current tick/round
  std::int64_t current_tick = 0;
  std::int32_t current_round = 0;
  DistributedRunStats::Rejected rejected;
  DistributedRunStats::RejectedClaims rejected_claims;
  std::uint64_t late_controls = 0;

  SampleListener<msgs::Control> control_listener;
  SampleListener<msgs::AgentStatus> status_listener;
  std::unique_ptr<DdsNode> node;
  std::unique_ptr<LivelinessKeeper> keeper;
  std::unique_ptr<TelemetryWriter> telemetry;  // for monitors (docs/viewer.md)
  fdds::DataWriter* scenario_writer = nullptr;
  fdds::DataWriter* run_status_writer = nullptr;
  fdds::DataWriter* tick_writer = nullptr;
  std::vector<fdds::DataWriter*> state_writers;  // one per UAV, on swarm/uav_state/<id>
  fdds::DataReader* control_reader = nullptr;
  msgs::RunStatus status;  // the last RunStatus written
  bool status_written = false;

  // The run (main thread only).
  std::unique_ptr<RunRecorder> recorder;
  std::optional<Plant> plant;
  std::optional<SwarmGuidance> guidance;  // the central assignment and the tick records
  std::vector<int> held_target;
  std::vector<std::uint64_t> missed;
  TickRecord record;
  DistributedRunStats stats;
  Clock::time_point run_start, last_progress;

  // ---- steps of run() ----
  std::optional<ExitCode> load();
  std::optional<ExitCode> start_dds();
  std::optional<ExitCode> gather_agents();
  void wait_for_sim_matches(Clock::time_point deadline);
  ExitCode run_ticks();
  std::optional<ExitCode> finish();

  // ---- steps of a tick ----
  void pace(std::int64_t k) const;
  std::vector<int> begin_tick(std::int64_t k);
  std::vector<int> apply_losses(std::int64_t k);  // caller holds m
  void publish_status(msgs::RunPhase phase, std::int64_t k);
  void publish_tick(std::int64_t k, std::int32_t round, const std::vector<int>& roster, bool finished);
  void publish_states(std::int64_t k);
  std::map<int, ControlSample> collect_controls(std::int64_t k, std::vector<int>& roster);
  void collect_lockstep(std::unique_lock<std::mutex>& lock, std::int64_t k, std::vector<int>& roster);
  void collect_realtime(std::unique_lock<std::mutex>& lock, std::int64_t k, const std::vector<int>& roster);
  std::vector<std::optional<InputVector>> record_tick(const std::map<int, ControlSample>& got);
  void report_progress(std::int64_t k);
  // An applied control's reported table (sim/link_reports): into distributed.tables, and
  // under emulated links a decision of the tick's LinkTick.
  void note_table(const ControlSample& c, LinkTick* tick);
  std::shared_ptr<LinkTick> start_link_tick(const Assignment& reference);
  std::vector<int> active_ids;  // the active UAVs of the tick being recorded, by id

  // ---- listeners (Fast DDS threads) ----
  void on_status(const msgs::AgentStatus& st, const fdds::SampleInfo& info);
  void on_control(const msgs::Control& c, const fdds::SampleInfo& info);
  void on_agent_liveliness(const fdds::LivelinessChangedStatus& st);
  void log_seat_events(const std::vector<Seats::SeatEvent>& events);  // caller holds m

  bool roster_complete(const std::vector<int>& roster) const {
    return std::all_of(roster.begin(), roster.end(), [&](int id) { return controls.count(id) != 0; });
  }
};

}  // namespace swarm::middleware
