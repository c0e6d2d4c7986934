#include "sim/swarm_sim_app.hpp"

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
#include "middleware/dds_node.hpp"
#include "middleware/liveliness_keeper.hpp"
#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"
#include "middleware/conversions.hpp"
#include "sim/control_check.hpp"
#include "sim/distributed_summary.hpp"
#include "sim/link_reports.hpp"
#include "sim/plant.hpp"
#include "sim/progress.hpp"
#include "sim/run_outputs.hpp"
#include "sim/seats.hpp"
#include "sim/swarm_guidance.hpp"
#include "sim/telemetry.hpp"

namespace swarm::middleware {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::rtps::GuidPrefix_t;

namespace {

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

Clock::time_point after(Clock::time_point start, double s) {
  return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// An agent whose Control liveliness lease expired is lost only if the lease has not come
// back kLossConfirmFraction x lease after. Why: on a starved host (measured at load average
// 20-50 on 2 cores) the sim's timer noticed expiries 20-320 ms before its receive thread got
// to the pending assertions ("lost", then "alive again"), and each such false loss changes
// the run. With the 0.5 s lease of swarms <= 15 UAVs a dead agent is lost 0.5 + 0.3 = 0.8 s
// after its last assertion at most (0.65 s at least), inside the 1 s bound for
// reassigning its target; larger swarms have longer leases (liveliness_lease_for).
constexpr double kLossConfirmFraction = 0.6;

// The logger "sim": every line carries "[swarm-sim]" (the launcher relays such lines).
std::shared_ptr<spdlog::logger> make_logger() {
  auto log = std::make_shared<spdlog::logger>(
      "sim", std::make_shared<spdlog::sinks::stdout_color_sink_mt>());
  log->set_pattern("%H:%M:%S.%e %^%l%$ [swarm-sim] %v");
  log->set_level(spdlog::default_logger()->level());
  return log;
}

}  // namespace

struct SwarmSimApp::Impl {
  Impl(const SimOptions& o, const std::atomic<bool>& stop_flag)
      : options(o), stop(stop_flag), log(make_logger()),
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
  void note_table(const ControlSample& c);
  std::shared_ptr<LinkTick> start_link_tick(const Assignment& reference);
  void note_linked_table(LinkTick& tick, const ControlSample& c);
  std::vector<int> active_ids;  // under links: the active UAVs of the tick being recorded

  // ---- listeners (Fast DDS threads) ----
  void on_status(const msgs::AgentStatus& st, const fdds::SampleInfo& info);
  void on_control(const msgs::Control& c, const fdds::SampleInfo& info);
  void on_agent_liveliness(const fdds::LivelinessChangedStatus& st);
  void log_seat_events(const std::vector<Seats::SeatEvent>& events);  // caller holds m

  bool roster_complete(const std::vector<int>& roster) const {
    return std::all_of(roster.begin(), roster.end(), [&](int id) { return controls.count(id) != 0; });
  }
};

// ---------------------------------------------------------------- listeners

void SwarmSimApp::Impl::log_seat_events(const std::vector<Seats::SeatEvent>& events) {
  for (const auto& [i, event] : events) {
    const int id = scenario.uavs[i].id;
    switch (event) {
      case Seats::Event::kLeaseFlap:
        log->info("agent {}: liveliness lease expired and came back within {} s", id,
                  seats->loss_confirm_s());
        break;
      case Seats::Event::kAliveAgain: warn("agent {} alive again", id); break;
      case Seats::Event::kLost: warn("agent {} lost (liveliness expired)", id); break;
      default: break;
    }
  }
}

void SwarmSimApp::Impl::on_status(const msgs::AgentStatus& st, const fdds::SampleInfo& info) {
  std::lock_guard lock(m);
  if (st.run_id() != run_id) return;
  const auto it = index_of.find(st.uav_id());
  if (it == index_of.end()) {
    ++rejected_claims.unknown_id;
    return;
  }
  const OwnerKey who = sender_key(writer_participant(info));
  if (st.state() == msgs::AGENT_READY) {
    switch (seats->on_ready(it->second, who, Clock::now())) {
      case Seats::Event::kReady:
        log->info("agent {} ready (pid {})", st.uav_id(), st.pid());
        progress->joined(st.uav_id(), st.pid());
        break;
      case Seats::Event::kSecondClaim:  // a real duplicate refuses itself too
        ++rejected_claims.taken;
        log->warn("refused a READY for uav {} (pid {}): another participant flies it", st.uav_id(), st.pid());
        break;
      case Seats::Event::kOtherSeat:
        ++rejected_claims.second_seat;
        log->warn("refused a READY for uav {} (pid {}): its participant flies another UAV",
                  st.uav_id(), st.pid());
        break;
      default: break;
    }
  } else if (st.state() == msgs::AGENT_LEAVING &&
             seats->on_leaving(it->second, who) == Seats::Event::kLeaving) {
    warn("agent {} is leaving", st.uav_id());
  }
  cv.notify_all();
}

// A Control or AgentStatus writer's liveliness changed (expired, back, or the writer went).
void SwarmSimApp::Impl::on_agent_liveliness(const fdds::LivelinessChangedStatus& st) {
  const OwnerKey who = sender_key(handle_participant(st.last_publication_handle));
  std::lock_guard lock(m);
  log_seat_events(seats->on_lease_change(who, st.not_alive_count_change, st.alive_count_change,
                                         Clock::now()));
  cv.notify_all();
}

void SwarmSimApp::Impl::on_control(const msgs::Control& msg, const fdds::SampleInfo& info) {
  std::lock_guard lock(m);
  if (msg.run_id() != run_id) return;
  const ControlSample c = from_msg(msg);
  // Content first, then who sent it (sim/control_check.hpp): every kind of bad sample is
  // counted as what it is.
  const auto it = index_of.find(c.uav_id);
  const bool known = it != index_of.end();
  const bool owner = known && seats->owned_by(it->second, sender_key(writer_participant(info)));
  const int num_targets = static_cast<int>(scenario.targets.size());
  const ControlVerdict verdict = check_control(
      {.known_id = known, .finite = c.u.allFinite(), .assigned_target = c.assigned_target,
       .num_targets = num_targets,
       .table_well_formed = table_assignment_well_formed(c.table_assignment, c.uav_id,
                                                         c.assigned_target, uav_ids, num_targets),
       .tick = c.tick,
       .round = c.round, .current_tick = current_tick, .current_round = current_round,
       .from_owner = owner});
  if (owner && (verdict == ControlVerdict::kApply || verdict == ControlVerdict::kLate)) {
    seats->note_control(it->second, Clock::now());  // the owner is alive, even if late
  }
  switch (verdict) {
    case ControlVerdict::kApply: break;
    case ControlVerdict::kUnknownId: ++rejected.unknown_id; return;
    case ControlVerdict::kNonfinite: ++rejected.nonfinite; return;
    case ControlVerdict::kMalformed: ++rejected.malformed; return;
    case ControlVerdict::kFuture: ++rejected.future; return;
    case ControlVerdict::kLate: ++late_controls; return;  // a tick or round already closed
    case ControlVerdict::kNotOwner: ++rejected.not_owner; return;
  }
  controls[c.uav_id] = c;
  cv.notify_all();
}

// ---------------------------------------------------------------- before tick 0

std::optional<ExitCode> SwarmSimApp::Impl::load() {
  try {
    scenario = load_scenario(options.scenario.empty() ? kDefaultScenario : options.scenario,
                             options.sets);
    // out/<name> only for a safe name (common/output_folder.hpp); else --out is needed.
    out = options.out_dir.empty() ? default_output_folder(scenario) : std::filesystem::path(options.out_dir);
    require_wire_limits(scenario);
  } catch (const ScenarioError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  for (std::size_t i = 0; i < scenario.uavs.size(); ++i) {
    index_of[scenario.uavs[i].id] = i;
    uav_ids.insert(scenario.uavs[i].id);
  }
  run_id = options.run_id != 0 ? options.run_id
                                : std::random_device{}() * 0x100000001ull ^
                                      static_cast<std::uint64_t>(Clock::now().time_since_epoch().count());
  const int n = static_cast<int>(scenario.uavs.size());
  lease_s = liveliness_lease_for(n);
  sizing = QosSizing{n, options.mode, 8};
  sizing.liveliness_lease_s = lease_s;
  sizing.over_interface = options.transport.mode != TransportMode::kLoopback;
  seats.emplace(scenario.uavs.size(), kLossConfirmFraction * lease_s);
  return std::nullopt;
}

// The participant, the endpoints, the recorder; then the scenario and RunStatus go out.
std::optional<ExitCode> SwarmSimApp::Impl::start_dds() {
  try {
    TransportOptions transport = options.transport;
    transport.host_discovery_server = true;  // the sim hosts it when discovery is kServer
    node = std::make_unique<DdsNode>("swarm-sim", transport);
    status_listener.on_sample = [this](const msgs::AgentStatus& st, const fdds::SampleInfo& i) {
      on_status(st, i);
    };
    control_listener.on_sample = [this](const msgs::Control& c, const fdds::SampleInfo& i) {
      on_control(c, i);
    };
    control_listener.on_liveliness = [this](const fdds::LivelinessChangedStatus& st) {
      on_agent_liveliness(st);
    };
    status_listener.on_liveliness = [this](const fdds::LivelinessChangedStatus& st) {
      on_agent_liveliness(st);
    };
    scenario_writer = node->make_writer(TopicId::kScenarioInfo, QosSizing{1, options.mode, 8});
    run_status_writer = node->make_writer(TopicId::kRunStatus, QosSizing{1, options.mode, 8});
    tick_writer = node->make_writer(TopicId::kTickInfo, sizing);
    for (const UavSpec& u : scenario.uavs) {
      state_writers.push_back(node->make_writer(
          TopicId::kUavState, sizing, get_uav_state_topic(node->participant(), u.id, sizing)));
    }
    node->make_reader(TopicId::kAgentStatus, sizing, &status_listener);
    control_reader = node->make_reader(TopicId::kControl, sizing, &control_listener);
    telemetry = std::make_unique<TelemetryWriter>(node->participant(), scenario, run_id, options.mode);
  } catch (const std::exception& e) {
    log->error("cannot start DDS: {}", e.what());
    return kExitFailure;
  }
  keeper = std::make_unique<LivelinessKeeper>(lease_s * kLivelinessPeriodFraction);
  keeper->add(tick_writer);
  try {
    recorder = std::make_unique<RunRecorder>(scenario, out, options.every);
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return kExitFailure;
  }
  msgs::ScenarioInfo info = to_scenario_info(run_id, scenario, options.mode, lease_s);
  scenario_writer->write(&info);
  status.run_id(run_id);
  publish_status(msgs::RUN_GATHERING, -1);
  log->info("run {:x}: scenario {} ({} UAVs), {} mode, domain {} ({})", run_id, scenario.name,
            scenario.uavs.size(), to_string(options.mode), options.transport.domain_id,
            describe(options.transport));
  progress->started(scenario.name, static_cast<int>(scenario.uavs.size()), scenario.params.num_steps() + 1,
                    to_string(options.mode), static_cast<int>(options.transport.domain_id));
  if (auto warning = ephemeral_port_warning(options.transport)) warn("{}", *warning);
  return std::nullopt;
}

// RunStatus: the phase and the UAVs with a live agent, written whenever either changes
// (idl/swarm_msgs.idl), so that a joiner can tell whether its id is taken.
void SwarmSimApp::Impl::publish_status(msgs::RunPhase phase, std::int64_t k) {
  std::vector<msgs::LiveUav> live;  // with their owners: agents accept rows and poses by them
  {
    std::lock_guard lock(m);
    for (std::size_t i = 0; i < seats->size(); ++i) {
      if (seats->ready(i)) live.push_back(to_live_uav(scenario.uavs[i].id, seats->owner(i)));
    }
  }
  std::sort(live.begin(), live.end(),
            [](const msgs::LiveUav& a, const msgs::LiveUav& b) { return a.uav_id() < b.uav_id(); });
  if (status_written && phase == status.phase() && live == status.live_uavs()) return;
  status.phase(phase);
  status.tick(k);
  status.live_uavs(std::move(live));
  run_status_writer->write(&status);
  status_written = true;
}

// Every agent must join before tick 0.
std::optional<ExitCode> SwarmSimApp::Impl::gather_agents() {
  const auto join_start = Clock::now();
  {
    std::unique_lock lock(m);
    const auto deadline = after(join_start, options.join_timeout_s);
    while (!seats->all_ready() && !stop.load() && Clock::now() < deadline) {
      cv.wait_for(lock, std::chrono::milliseconds(50));
      log_seat_events(seats->confirm_losses(Clock::now()));  // a claim that lapsed frees its seat
      lock.unlock();
      publish_status(msgs::RUN_GATHERING, -1);
      lock.lock();
    }
    if (stop.load()) return kExitInterrupted;
    if (!seats->all_ready()) {
      std::string missing;
      for (std::size_t i = 0; i < seats->size(); ++i) {
        if (!seats->ready(i)) missing += " " + std::to_string(scenario.uavs[i].id);
      }
      log->error("agents{} did not join within {} s", missing, options.join_timeout_s);
      return kExitFailure;
    }
  }
  if (options.mode == RunMode::kRealtime) wait_for_sim_matches(after(join_start, options.join_timeout_s));
  if (stop.load()) return kExitInterrupted;
  stats.join_s = seconds_since(join_start);
  log->info("all {} agents joined in {:.2f} s", scenario.uavs.size(), stats.join_s);
  progress->all_joined(static_cast<int>(scenario.uavs.size()), stats.join_s);
  return std::nullopt;
}

// Realtime: the wall clock starts once the sim's own endpoints have matched the agents' —
// each UAV's UavState writer its agent's reader, the TickInfo writer and the Control reader
// (at least) one endpoint per agent. An agent's READY says that it matched the sim, but
// discovery is not symmetric: under datagram loss the sim's side can lag by seconds (2.9.1's
// endpoint discovery repairs with a 1 s heartbeat), and a best-effort UavState writer that
// has not matched its agent's reader sends it nothing — that vehicle flies in failsafe from
// tick 0 (measured: 3 of 10 UAVs, one for 2 s, at 10 % loss). Bounded by the join deadline;
// then the run starts anyway, with a warning naming the UAVs.
void SwarmSimApp::Impl::wait_for_sim_matches(Clock::time_point deadline) {
  const auto agents = static_cast<std::int32_t>(state_writers.size());
  auto unmatched = [&] {
    std::string ids;
    fdds::PublicationMatchedStatus w;
    for (std::size_t i = 0; i < state_writers.size(); ++i) {
      if (state_writers[i]->get_publication_matched_status(w) != ReturnCode_t::RETCODE_OK ||
          w.current_count < 1) {
        ids += " " + std::to_string(scenario.uavs[i].id);
      }
    }
    fdds::SubscriptionMatchedStatus r;
    if (tick_writer->get_publication_matched_status(w) != ReturnCode_t::RETCODE_OK ||
        w.current_count < agents) {
      ids += " (TickInfo " + std::to_string(w.current_count) + " of " + std::to_string(agents) + ")";
    }
    if (control_reader->get_subscription_matched_status(r) != ReturnCode_t::RETCODE_OK ||
        r.current_count < agents) {
      ids += " (Control " + std::to_string(r.current_count) + " of " + std::to_string(agents) + ")";
    }
    return ids;
  };
  std::string missing = unmatched();
  while (!missing.empty() && !stop.load() && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    missing = unmatched();
  }
  if (!missing.empty() && !stop.load()) {
    log->warn("starting before the sim matched every agent's endpoints:{}", missing);
  }
}

// ---------------------------------------------------------------- a tick

void SwarmSimApp::Impl::pace(std::int64_t k) const {
  if (options.mode == RunMode::kRealtime) {
    // Realtime: tick k starts at wall time k dt after the start, whatever the agents do.
    std::this_thread::sleep_until(after(run_start, static_cast<double>(k) * scenario.params.dt));
  } else if (options.max_rate > 0.0) {
    // Paced lockstep (--max-rate): the same ticks, no sooner than k / rate after tick 0.
    std::this_thread::sleep_until(after(run_start, static_cast<double>(k) / options.max_rate));
  }
}

// The one path for losses: pending losses freeze their (active) vehicles. Returns the ids
// frozen now. Caller holds m.
std::vector<int> SwarmSimApp::Impl::apply_losses(std::int64_t k) {
  log_seat_events(seats->confirm_losses(Clock::now()));
  std::vector<int> lost;
  for (std::size_t i : seats->take_losses()) {
    PlantVehicle& v = plant->vehicles()[i];
    if (v.status != VehicleStatus::kActive) continue;
    v.status = VehicleStatus::kLost;
    stats.losses.push_back({v.id, k, plant->time(), seats->silent_s(i, Clock::now())});
    lost.push_back(v.id);
  }
  return lost;
}

// Opens tick k: losses and rejoins noticed since the last tick; returns the roster.
std::vector<int> SwarmSimApp::Impl::begin_tick(std::int64_t k) {
  std::lock_guard lock(m);
  current_tick = k;
  current_round = 0;
  controls.clear();
  apply_losses(k);
  for (std::size_t i : seats->take_rejoins()) {
    PlantVehicle& v = plant->vehicles()[i];
    if (v.status != VehicleStatus::kLost) continue;
    v.status = VehicleStatus::kActive;
    log->info("agent {} rejoined at tick {}", v.id, k);
  }
  std::vector<int> roster;
  for (std::size_t i = 0; i < seats->size(); ++i) {
    const PlantVehicle& v = plant->vehicles()[i];
    if (v.status == VehicleStatus::kActive && seats->ready(i)) roster.push_back(v.id);
  }
  return roster;
}

void SwarmSimApp::Impl::publish_tick(std::int64_t k, std::int32_t round,
                                     const std::vector<int>& roster, bool finished) {
  msgs::TickInfo t = to_msg(
      run_id, TickAnnouncement{k, static_cast<double>(k) * scenario.params.dt, round, roster, finished});
  tick_writer->write(&t);
  keeper->note_write(tick_writer);
}

void SwarmSimApp::Impl::publish_states(std::int64_t k) {
  for (std::size_t i = 0; i < plant->vehicles().size(); ++i) {
    const PlantVehicle& v = plant->vehicles()[i];
    msgs::UavState st = to_msg(run_id, UavStateSample{v.id, k, plant->time(), v.x, v.status});
    state_writers[i]->write(&st);
  }
}

// Lockstep: every roster member's Control of the tick's current round. An agent lost during
// the tick shrinks the roster and the tick runs again (next round). Throws when the tick
// stalls. Caller holds `lock`.
void SwarmSimApp::Impl::collect_lockstep(std::unique_lock<std::mutex>& lock, std::int64_t k,
                                         std::vector<int>& roster) {
  auto last_change = Clock::now();
  // Tick 0 also waits for the agents to match EACH OTHER (their rows of tick 0): discovery
  // that is still going on after every agent matched the sim — minutes for 100 participants
  // on 2 cores — so it gets the join timeout if that is longer.
  const double stall_limit_s =
      k == 0 ? std::max(options.stall_timeout_s, options.join_timeout_s) : options.stall_timeout_s;
  while (!stop.load()) {
    const std::vector<int> lost = apply_losses(k);
    if (!lost.empty()) {
      for (int id : lost) roster.erase(std::remove(roster.begin(), roster.end(), id), roster.end());
      ++stats.rounds_repeated;
      current_round += 1;
      controls.clear();
      lock.unlock();
      publish_status(msgs::RUN_RUNNING, k);
      publish_tick(k, current_round, roster, false);
      lock.lock();
      last_change = Clock::now();
      continue;
    }
    if (roster_complete(roster)) return;
    if (seconds_since(last_change) > stall_limit_s) {
      std::string waiting;
      for (int id : roster) {
        if (!controls.count(id)) waiting += " " + std::to_string(id);
      }
      throw std::runtime_error("tick " + std::to_string(k) + " stalled for " +
                               std::to_string(stall_limit_s) + " s waiting for agents" + waiting);
    }
    cv.wait_for(lock, std::chrono::milliseconds(20));
  }
}

// Realtime: the tick closes on the wall clock, whatever has arrived. Caller holds `lock`.
void SwarmSimApp::Impl::collect_realtime(std::unique_lock<std::mutex>& lock, std::int64_t k,
                                         const std::vector<int>& roster) {
  const auto deadline = after(run_start, static_cast<double>(k + 1) * scenario.params.dt);
  while (!stop.load() && Clock::now() < deadline) {
    if (roster_complete(roster)) break;
    cv.wait_until(lock, deadline);
  }
}

std::map<int, ControlSample> SwarmSimApp::Impl::collect_controls(std::int64_t k,
                                                                 std::vector<int>& roster) {
  std::unique_lock lock(m);
  if (options.mode == RunMode::kLockstep) {
    collect_lockstep(lock, k, roster);
  } else {
    collect_realtime(lock, k, roster);
  }
  return controls;
}

// Records the tick with the controls received and checks them against the central
// assignment. Returns the plant's inputs: the control received, or none (realtime: late or
// lost), for which the plant applies its failsafe (MODEL.md §8) — the record shows that.
std::vector<std::optional<InputVector>> SwarmSimApp::Impl::record_tick(
    const std::map<int, ControlSample>& got) {
  // The decentralized assignment must equal what the sim computes centrally — with ideal
  // links. Under emulated links agents decide on what they heard: summary.json "links".
  const Assignment& central = guidance->assign_active(*plant, record);
  const std::uint64_t central_digest = assignment_digest(central);
  bool mismatch = false;
  std::shared_ptr<LinkTick> link_tick = start_link_tick(central);
  std::vector<std::optional<InputVector>> inputs(plant->vehicles().size());
  for (std::size_t i = 0; i < plant->vehicles().size(); ++i) {
    const PlantVehicle& v = plant->vehicles()[i];
    if (v.status != VehicleStatus::kActive) continue;
    if (const auto c = got.find(v.id); c != got.end()) {
      inputs[i] = c->second.u;
      held_target[i] = c->second.assigned_target;
      if (link_tick) {
        note_linked_table(*link_tick, c->second);
      } else {
        mismatch = mismatch || c->second.assignment_digest != central_digest ||
                   c->second.assigned_target != central.target_of(v.id);
        note_table(c->second);
      }
    } else {
      ++missed[i];  // realtime: late or missing; the vehicle flies on its last target's law
    }
    UavTickRecord& r = record.uavs[i];
    r.u = plant->control_for(i, inputs[i]);
    r.target_index = held_target[i];
    r.ref = reference_for(guidance->field(), held_target[i], v.altitude_cmd).R;
  }
  stats.assignment_mismatch_ticks += mismatch;
  record.links = std::move(link_tick);
  recorder->record(record);
  return inputs;
}

// The table an applied control was decided on, into distributed.tables (a negative count
// from a broken agent counts as 0: it is a report, not an input of the plant).
void SwarmSimApp::Impl::note_table(const ControlSample& c) {
  auto n = [](std::int32_t v) { return static_cast<std::int64_t>(std::max<std::int32_t>(0, v)); };
  stats.tables.add(c.table_missing <= 0, n(c.table_rows), n(c.table_age_sum), n(c.table_age_max));
}

// Under emulated links: the tick's LinkTick (its decisions follow), else null.
std::shared_ptr<LinkTick> SwarmSimApp::Impl::start_link_tick(const Assignment& reference) {
  if (!scenario.links) return nullptr;
  auto tick = std::make_shared<LinkTick>();
  tick->k = record.k;
  tick->t = record.t;
  tick->reference = reference;
  tick->num_targets = static_cast<int>(scenario.targets.size());
  active_ids.clear();
  for (const PlantVehicle& v : plant->vehicles()) {
    if (v.status == VehicleStatus::kActive) active_ids.push_back(v.id);
  }
  std::sort(active_ids.begin(), active_ids.end());
  return tick;
}

// An applied control's table under emulated links: a decision of the tick (sim/link_reports),
// and into distributed.tables.
void SwarmSimApp::Impl::note_linked_table(LinkTick& tick, const ControlSample& c) {
  const ReportedTable reported{c.uav_id, c.assigned_target, c.table_assignment, c.table_rows,
                               c.table_missing, c.table_age_sum, c.table_age_max};
  LinkDecision d = to_decision(reported, active_ids);
  stats.tables.add(d.complete, d.rows_used, d.age_sum, d.age_max);
  tick.decisions.push_back(std::move(d));  // plant order is id order: sorted by uav id
}

void SwarmSimApp::Impl::report_progress(std::int64_t k) {
  const std::int64_t steps = scenario.params.num_steps();
  if ((options.quiet && !progress->enabled()) || (seconds_since(last_progress) < 1.0 && k != steps)) return;
  last_progress = Clock::now();
  const double wall = seconds_since(run_start);
  const double rate = wall > 0 ? static_cast<double>(k + 1) / wall : 0.0;
  progress->tick(k + 1, steps + 1, plant->time(), scenario.params.t_end, rate);
  if (options.quiet) return;
  std::fprintf(stderr, "[swarm-sim] t = %.2f / %.2f s, tick %lld / %lld, %.0f ticks/s\n", plant->time(),
               scenario.params.t_end, static_cast<long long>(k + 1), static_cast<long long>(steps + 1), rate);
}

// Ticks 0 .. num_steps; then the last TickInfo (finished).
ExitCode SwarmSimApp::Impl::run_ticks() {
  const std::int64_t steps = scenario.params.num_steps();
  plant.emplace(scenario);
  guidance.emplace(scenario);
  held_target.assign(scenario.uavs.size(), kCentroid);
  missed.assign(scenario.uavs.size(), 0);
  run_start = last_progress = Clock::now();
  try {
    for (std::int64_t k = 0; k <= steps; ++k) {
      if (stop.load()) {
        log->warn("interrupted at tick {}: no outputs written", k);
        return kExitInterrupted;
      }
      pace(k);
      const auto tick_start = Clock::now();
      std::vector<int> roster = begin_tick(k);
      publish_status(msgs::RUN_RUNNING, k);
      publish_tick(k, 0, roster, false);
      publish_states(k);
      const std::map<int, ControlSample> got = collect_controls(k, roster);
      if (stop.load()) continue;  // handled at the top of the loop
      const std::vector<std::optional<InputVector>> inputs = record_tick(got);
      telemetry->offer(record, k == steps);
      stats.tick_latency_ms.push(seconds_since(tick_start) * 1e3);
      if (k < steps) plant->step(inputs);
      report_progress(k);
    }
  } catch (const std::exception& e) {
    log->error("run failed: {}", e.what());
    publish_status(msgs::RUN_FINISHED, plant->tick());
    publish_tick(plant->tick(), 0, {}, true);
    return kExitFailure;
  }
  if (stop.load()) return kExitInterrupted;
  publish_status(msgs::RUN_FINISHED, steps + 1);
  publish_tick(steps + 1, 0, {}, true);
  return kExitOk;
}

// ---------------------------------------------------------------- after the last tick

// summary.json (with its "distributed" section) and trajectory.csv go into place.
std::optional<ExitCode> SwarmSimApp::Impl::finish() {
  stats.wall_s = seconds_since(run_start);
  stats.ticks = scenario.params.num_steps() + 1;
  stats.run_id = run_id;
  stats.domain = options.transport.domain_id;
  stats.liveliness_lease_s = lease_s;
  stats.heartbeat_period_s = sizing.heartbeat_period();
  stats.age_limit_ticks = age_limit_ticks(scenario.params.row_age_limit, scenario.params.dt);
  stats.agents = static_cast<int>(scenario.uavs.size());
  for (std::size_t i = 0; i < missed.size(); ++i) stats.missed_controls.emplace_back(scenario.uavs[i].id, missed[i]);
  nlohmann::json extra;
  {
    std::lock_guard lock(m);
    stats.late_controls = late_controls;
    stats.lease_flaps = seats->lease_flaps();
    stats.rejected_controls = rejected;
    stats.rejected_claims = rejected_claims;
    extra["mode"] = std::string(to_string(options.mode));
    extra["distributed"] = distributed_summary(stats);
  }
  try {
    recorder->finish(extra);
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return kExitFailure;
  }
  log->info("done: {} ticks in {:.2f} s ({:.0f} ticks/s), outputs in {}", stats.ticks,
            stats.wall_s, static_cast<double>(stats.ticks) / stats.wall_s, out.string());
  progress->finished(stats.ticks, stats.wall_s, static_cast<double>(stats.ticks) / stats.wall_s);
  return std::nullopt;
}

// ---------------------------------------------------------------- SwarmSimApp

SwarmSimApp::SwarmSimApp(SimOptions options) : options_(std::move(options)) {}
SwarmSimApp::~SwarmSimApp() {
  if (impl_) impl_->keeper.reset();
}

int SwarmSimApp::run() {
  impl_ = std::make_unique<Impl>(options_, stop_);
  Impl& s = *impl_;
  if (auto code = s.load()) return *code;
  if (auto code = s.start_dds()) return *code;
  if (auto code = s.gather_agents()) return *code;
  if (const ExitCode code = s.run_ticks(); code != kExitOk) return code;
  if (auto code = s.finish()) return *code;
  // Give the agents a moment to read the final TickInfo before the participant goes.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return kExitOk;
}

}  // namespace swarm::middleware
