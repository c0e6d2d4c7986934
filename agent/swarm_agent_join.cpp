#include "agent/swarm_agent_internal.hpp"

namespace swarm::middleware {

using namespace detail;  // NOLINT: the Impl's constants and helpers

// ---------------------------------------------------------------- joining

// Waits for a sim's scenario (TRANSIENT_LOCAL: also for an agent started after the sim).
std::optional<ExitCode> SwarmAgent::Impl::wait_for_scenario() {
  scenario_listener.on_sample = [this](const msgs::ScenarioInfo& i, const fdds::SampleInfo& si) {
    on_scenario(i, si);
  };
  try {
    node->make_reader(TopicId::kScenarioInfo, QosSizing{1, RunMode::kLockstep, 8}, &scenario_listener);
  } catch (const std::exception& e) {
    log->error("cannot create its DDS endpoints: {}", e.what());
    return kExitFailure;
  }
  msgs::ScenarioInfo info;
  {
    std::unique_lock lock(m);
    const auto deadline = Clock::now() + seconds(options.join_timeout_s);
    while (!scenario_info && !stop.load() && Clock::now() < deadline) {
      cv.wait_for(lock, std::chrono::milliseconds(50));
    }
    if (stop.load()) return kExitInterrupted;
    if (!scenario_info) {
      log->error("no sim published a scenario on domain {} within {} s",
                 options.transport.domain_id, options.join_timeout_s);
      return kExitFailure;
    }
    info = *scenario_info;
  }
  try {
    run = from_scenario_info(info);
  } catch (const std::exception& e) {
    log->error("the sim's scenario is unusable: {}", e.what());
    return kExitFailure;
  }
  return std::nullopt;
}

// The participant, the scenario, the policy and the protocol's own AgentCore.
std::optional<ExitCode> SwarmAgent::Impl::join(const PolicyFactory& factory) {
  try {
    node = std::make_unique<DdsNode>("swarm-agent-" + std::to_string(id), options.transport);
  } catch (const std::exception& e) {
    log->error("cannot join the swarm: {}", e.what());
    return kExitFailure;
  }
  self = node->guid_prefix();
  log->info("joining domain {} ({})", options.transport.domain_id, describe(options.transport));
  if (auto warning = ephemeral_port_warning(options.transport)) log->warn("{}", *warning);
  if (auto code = wait_for_scenario()) return code;
  const Scenario& scenario = run->scenario;
  try {
    policy = factory(scenario, id);
  } catch (const std::exception& e) {
    log->error("cannot fly in scenario {}: {}", scenario.name, e.what());
    return kExitFailure;
  }
  core.emplace(scenario, id);
  addressing.emplace(*core);
  Inbox::Config config;
  config.self_id = id;
  for (const UavSpec& u : scenario.uavs) config.known_ids.insert(u.id);
  config.num_targets = scenario.targets.size();
  config.lockstep = run->mode == RunMode::kLockstep;
  {
    std::lock_guard lock(m);
    run_id = run->run_id;
    known_ids = config.known_ids;
    last_tick = scenario.params.num_steps() + 1;
    inbox.emplace(std::move(config));
    inbox->set_refusal_observer([this](const Refusal& r) {
      log_rejection(r.topic, r.uav_id, r.tick, to_string(r.reason));
    });
  }
  sizing = QosSizing{static_cast<int>(scenario.uavs.size()), run->mode, 8};
  sizing.liveliness_lease_s = run->liveliness_lease_s;
  sizing.over_interface = options.transport.mode != TransportMode::kLoopback;
  const std::int64_t age_limit = age_limit_ticks(scenario.params.row_age_limit, scenario.params.dt);
  age_rule.emplace(run->mode == RunMode::kLockstep, age_limit);
  if (scenario.links) link_filter.emplace(id, *scenario.links, age_limit);
  return std::nullopt;
}

// Is an agent with this id already live? agent/duplicate_check.hpp: the sim's RunStatus
// still naming another participant the owner of this id once a dead one would have been
// dropped (a READY from anyone else decides nothing: docs/trust.md). A restarted agent whose
// predecessor died waits here until the sim has declared that one lost. TickInfo is read
// from here on: it matches while the check runs.
std::optional<ExitCode> SwarmAgent::Impl::check_duplicate() {
  run_status_listener.on_sample = [this](const msgs::RunStatus& st, const fdds::SampleInfo& si) {
    on_run_status(st, si);
  };
  tick_listener.on_sample = [this](const msgs::TickInfo& t, const fdds::SampleInfo& si) { on_tick(t, si); };
  tick_listener.on_liveliness = [this](const fdds::LivelinessChangedStatus& st) {
    on_tick_liveliness(st);
  };
  try {
    node->make_reader(TopicId::kRunStatus, QosSizing{1, RunMode::kLockstep, 8}, &run_status_listener);
    node->make_reader(TopicId::kTickInfo, sizing, &tick_listener);
  } catch (const std::exception& e) {
    log->error("cannot create its DDS endpoints: {}", e.what());
    return kExitFailure;
  }
  const auto start = Clock::now();
  const double lease_s = run->liveliness_lease_s;
  const DuplicateDeadlines deadlines{start + seconds(options.duplicate_check_s),
                                     start + seconds(1.6 * lease_s + 0.2),  // lease + 0.6 lease + margin
                                     start + seconds(options.join_timeout_s)};
  std::unique_lock lock(m);
  DuplicateVerdict verdict;
  while (!stop.load()) {
    DuplicateEvidence evidence;
    evidence.uav_id = id;
    if (run_status) {
      evidence.phase = from_msg(run_status->phase());
      const auto owners = owners_from_msg(*run_status);
      const auto owner = owners.find(id);
      evidence.live_in_status = owner != owners.end() && owner->second != sender_key(self);
    }
    verdict = judge_duplicate(evidence, deadlines, Clock::now());
    if (verdict.kind != DuplicateVerdict::Kind::kWait) break;
    cv.wait_for(lock, std::chrono::milliseconds(20));
  }
  if (stop.load()) return kExitInterrupted;
  if (verdict.kind == DuplicateVerdict::Kind::kRefuse) {
    log->error("refused: an agent with uav id {} is already live in run {:x} ({})", id, run_id,
               verdict.why);
    return kExitDuplicateId;
  }
  log->debug("no other agent flies uav {}: {}", id, verdict.why);
  return std::nullopt;
}

// The endpoints of the tick protocol, the liveliness keeper, then READY.
std::optional<ExitCode> SwarmAgent::Impl::make_endpoints() {
  fdds::DataReader* state_reader = nullptr;
  state_listener.on_sample = [this](const msgs::UavState& t, const fdds::SampleInfo& i) { on_state(t, i); };
  distances_listener.on_sample = [this](const msgs::TargetDistances& t, const fdds::SampleInfo& i) {
    on_distances(t, i);
  };
  pose_listener.on_sample = [this](const msgs::Pose& t, const fdds::SampleInfo& i) { on_pose(t, i); };
  try {
    distances_writer = node->make_writer(TopicId::kTargetDistances, sizing);
    // Addressed from the start to the pose peers of the scenario's initial states (known
    // to every agent): the matching then happens during the join, not as a stall of tick
    // 0 (measured: a recipient matched after the write waited for the 0.1 s heartbeat).
    std::vector<std::string> partitions;
    for (int p : addressing->initial_recipients()) partitions.push_back(pose_partition(p));
    pose_writer = node->make_partitioned_writer(TopicId::kPose, sizing, partitions);
    control_writer = node->make_writer(TopicId::kControl, sizing);
    status_writer = node->make_writer(TopicId::kAgentStatus, sizing);
    state_reader = node->make_reader(TopicId::kUavState, sizing, &state_listener,
                                     get_uav_state_topic(node->participant(), id, sizing));
    node->make_reader(TopicId::kTargetDistances, sizing, &distances_listener);
    node->make_partitioned_reader(TopicId::kPose, sizing, &pose_listener, {pose_partition(id)});
  } catch (const std::exception& e) {
    log->error("cannot create its DDS endpoints: {}", e.what());
    return kExitFailure;
  }
  keeper = std::make_unique<LivelinessKeeper>(run->liveliness_lease_s * kLivelinessPeriodFraction);
  keeper->add(control_writer);
  keeper->add(status_writer);
  if (run->mode == RunMode::kRealtime) wait_for_sim_match(*state_reader);
  {
    std::lock_guard lock(m);
    last_sim_activity = Clock::now();
  }
  publish_status(msgs::AGENT_READY);
  const Scenario& scenario = run->scenario;
  log->info("joined run {:x}: scenario {} ({} UAVs, {} targets), {}", run_id, scenario.name,
            scenario.uavs.size(), scenario.targets.size(), to_string(run->mode));
  return std::nullopt;
}

// Realtime: READY only once the sim can hear this agent's Control and this agent the sim's
// UavState — the sim starts the wall clock when every agent is READY, and under datagram
// loss discovery can lag by seconds (every tick without a control is a tick of failsafe).
// Bounded by the join timeout; then READY anyway, with a warning.
void SwarmAgent::Impl::wait_for_sim_match(fdds::DataReader& state_reader) {
  const auto deadline = Clock::now() + seconds(options.join_timeout_s);
  fdds::PublicationMatchedStatus control;
  fdds::SubscriptionMatchedStatus state;
  while (!stop.load() && Clock::now() < deadline) {
    control_writer->get_publication_matched_status(control);
    state_reader.get_subscription_matched_status(state);
    if (control.current_count > 0 && state.current_count > 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!stop.load()) log->warn("READY without a match of its Control or UavState with the sim");
}

void SwarmAgent::Impl::publish_status(msgs::AgentState state) {
  msgs::AgentStatus st;
  st.uav_id(id);
  st.run_id(run_id);
  st.state(state);
  st.pid(static_cast<int32_t>(::getpid()));
  {
    std::lock_guard lock(m);
    st.rejected_samples(stats_locked().rejected_total());
  }
  status_writer->write(&st);
}

AgentStats SwarmAgent::Impl::stats_locked() const {
  AgentStats st = counters;
  if (inbox) {
    const InboxStats& in = inbox->stats();
    st.rejected_nonfinite += in.rejected_nonfinite;
    st.rejected_unknown_id += in.rejected_unknown_id;
    st.rejected_stale_tick += in.rejected_stale_tick;
    st.rejected_future_tick += in.rejected_future_tick;
    st.rejected_malformed += in.rejected_malformed;
    st.rejected_not_owner += in.rejected_not_owner;
    st.rows_received += in.rows_received;
    st.poses_received += in.poses_received;
    st.poses_replayed += in.poses_replayed;
  }
  return st;
}

// Leaves the run: LEAVING unless it finished, the counters in the log. Caller does not hold m.
ExitCode SwarmAgent::Impl::finish(ExitCode code, const std::string& why) {
  if (code != kExitOk) publish_status(msgs::AGENT_LEAVING);
  AgentStats st;
  {
    std::lock_guard lock(m);
    st = stats_locked();
  }
  log->info(
      "{}: {} ticks, rejected {} (nonfinite {}, unknown id {}, stale tick {}, future tick {}, "
      "malformed {}, not owner {}, not sim {})",
      why, st.ticks, st.rejected_total(), st.rejected_nonfinite, st.rejected_unknown_id,
      st.rejected_stale_tick, st.rejected_future_tick, st.rejected_malformed, st.rejected_not_owner,
      st.rejected_not_sim.total());
  const SimTopicCounts& ns = st.rejected_not_sim;
  const SimTopicCounts& other = st.other_run;
  log->info(
      "sim topics: not from the run's sim (rejected): scenario info {}, run status {}, tick info "
      "{}, uav state {}; of other runs (ignored): scenario info {}, run status {}, tick info {}, "
      "uav state {}",
      ns.scenario_info, ns.run_status, ns.tick_info, ns.uav_state, other.scenario_info,
      other.run_status, other.tick_info, other.uav_state);
  log->info(
      "received: tick infos {}, states {}, rows {}, poses {} (+{} replayed); poses needed {}; "
      "pose recipient changes {}",
      st.tick_infos_received, st.states_received, st.rows_received, st.poses_received,
      st.poses_replayed, st.poses_needed, st.pose_recipient_changes);
  log->info(
      "tables: {} decisions, {} on incomplete tables, {} rows of others (max age {} ticks); "
      "{} ticks announced by the own state, {} decided from an older state",
      st.tables.decisions, st.tables.incomplete, st.tables.rows, st.tables.age_max,
      st.ticks_from_state, st.stale_states_used);
  keeper.reset();
  return code;
}

}  // namespace swarm::middleware
