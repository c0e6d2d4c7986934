#include "sim/swarm_sim_internal.hpp"

namespace swarm::middleware {

using namespace detail;  // NOLINT: the Impl's constants and helpers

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
