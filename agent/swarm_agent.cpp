#include "agent/swarm_agent.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "agent/age_rule.hpp"
#include "agent/link_filter.hpp"
#include "agent/duplicate_check.hpp"
#include "agent/inbox.hpp"
#include "agent/pose_addressing.hpp"
#include "common/links.hpp"
#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"
#include "middleware/conversions.hpp"
#include "middleware/dds_node.hpp"
#include "middleware/liveliness_keeper.hpp"

namespace swarm::middleware {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::rtps::GuidPrefix_t;

PolicyFactory stock_policy() {
  return [](const Scenario& scenario, int uav_id) -> Policy {
    auto core = std::make_shared<AgentCore>(scenario, uav_id);
    return [core](const TickContext& ctx) {
      const AgentCore::Decision d = core->decide(ctx.t, ctx.state, ctx.table, ctx.neighbours);
      const std::uint64_t digest = assignment_digest(d.assignment);
      return TickOutput{d.guidance.control.u, d.guidance.target_index, digest, d.assignment};
    };
  };
}

namespace {

// How long the sim's TickInfo liveliness may stay lost before the agent leaves, in leases
// (1 s at the 0.5 s lease of small swarms).
constexpr double kSimGraceLeases = 2.0;
constexpr auto kInboxPoll = std::chrono::milliseconds(100);
constexpr std::uint64_t kMaxRejectionsLogged = 20;
// Ticks of TickInfo and own UavState kept ahead of the one worked on (the oldest go first).
constexpr std::size_t kMaxPendingTicks = TickWindow::kEarlyWindowTicks;
// Realtime: how long into a tick (fraction of dt, from the moment the agent takes it up) it
// waits for its own state of that tick before deciding from its newest older one.
constexpr double kStateGraceFraction = 0.3;

bool all_finite(const StateVector& x, double t) {
  return std::isfinite(t) && x.allFinite();
}

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// The logger "agent": every line carries "[agent <id>]" (the same text as the process's
// other lines, which use the default logger's pattern).
std::shared_ptr<spdlog::logger> make_logger(int id) {
  auto log = std::make_shared<spdlog::logger>(
      "agent", std::make_shared<spdlog::sinks::stdout_color_sink_mt>());
  log->set_pattern("%H:%M:%S.%e %^%l%$ [agent " + std::to_string(id) + "] %v");
  log->set_level(spdlog::default_logger()->level());
  return log;
}

}  // namespace

struct SwarmAgent::Impl {
  Impl(const AgentOptions& o, const std::atomic<bool>& stop_flag)
      : options(o), id(o.uav_id), stop(stop_flag), log(make_logger(o.uav_id)),
        pin(o.expected_run_id) {}

  const AgentOptions& options;
  const int id;
  const std::atomic<bool>& stop;
  std::shared_ptr<spdlog::logger> log;
  std::mutex m;
  std::condition_variable cv;

  // ---- received (guarded by m) ----
  std::optional<msgs::ScenarioInfo> scenario_info;
  SimPin pin;  // the run's sim participant: the only source of the sim's topics
  std::map<std::int64_t, TickAnnouncement> ticks;  // latest round of each tick
  std::map<std::int64_t, UavStateSample> states;
  std::optional<Inbox> inbox;  // rows and poses; exists once the scenario is known
  std::optional<Clock::time_point> sim_not_alive_since;  // TickInfo writer's lease expired
  std::optional<msgs::RunStatus> run_status;  // the sim's latest (owners, the duplicate check)
  AgentStats counters;  // what the inbox does not count
  // Realtime (MODEL.md §9): the newest TickInfo's roster and tick, and the newest own state,
  // so that a tick whose TickInfo or UavState was lost is still decided.
  std::vector<int> last_roster;
  std::int64_t last_announced = -1;
  std::optional<UavStateSample> newest_state;
  std::optional<AgeRule> age_rule;  // what of the inbox a decision uses (MODEL.md §9)
  std::optional<LinkFilter> link_filter;  // scenario `links:`: what this UAV hears (MODEL.md §10)
  std::uint64_t rejections_logged = 0;
  Clock::time_point last_sim_activity = Clock::now();

  // ---- run constants (set by join(), before the tick endpoints exist) ----
  std::uint64_t run_id = 0;
  std::optional<RunDescription> run;
  std::set<int> known_ids;       // the scenario's UAV ids (rosters are checked against them)
  std::int64_t last_tick = 0;    // num_steps + 1: the tick of the final TickInfo
  GuidPrefix_t self;
  QosSizing sizing;
  Policy policy;
  std::optional<AgentCore> core;  // own row and pose peers: protocol, not policy
  std::optional<PoseAddressing> addressing;

  // Listeners outlive the node (declared first, destroyed last).
  SampleListener<msgs::ScenarioInfo> scenario_listener;
  SampleListener<msgs::TickInfo> tick_listener;
  SampleListener<msgs::UavState> state_listener;
  SampleListener<msgs::TargetDistances> distances_listener;
  SampleListener<msgs::Pose> pose_listener;
  SampleListener<msgs::RunStatus> run_status_listener;
  std::unique_ptr<DdsNode> node;
  std::unique_ptr<LivelinessKeeper> keeper;
  fdds::DataWriter* distances_writer = nullptr;
  fdds::DataWriter* pose_writer = nullptr;
  fdds::DataWriter* control_writer = nullptr;
  fdds::DataWriter* status_writer = nullptr;

  // ---- the tick being worked on (main thread only) ----
  struct TickWork {
    std::int64_t k = -1;           // tick being worked on
    std::int32_t done_round = -1;  // round of k whose Control was published
    bool row_sent = false;
    bool pose_sent = false;
    std::optional<DistanceRow> own_row;
    std::optional<UavStateSample> own_state;
    std::vector<DistanceRow> table;  // this tick's rows of the roster, roster order
    std::vector<int> peers;
    std::vector<NeighbourBody> neighbours;
    Clock::time_point started = Clock::now();  // when the agent took up tick k
    std::optional<Clock::time_point> wake_at;  // realtime: re-check then even without news
    TableUse use;                              // the table's rows of others and their ages
    bool links_applied = false;                // the tick's samples offered to link_filter
  };
  TickWork work;

  // What a step of the tick leaves the loop to do.
  enum class Next { kProceed, kWait, kAgain, kLeave };
  struct Leave {
    ExitCode code = kExitOk;
    const char* why = "";
  };
  Leave leave;  // set with Next::kLeave

  Next leave_with(ExitCode code, const char* why) {
    leave = {code, why};
    return Next::kLeave;
  }

  // ---- steps of run() ----
  std::optional<ExitCode> join(const PolicyFactory& factory);
  std::optional<ExitCode> wait_for_scenario();
  std::optional<ExitCode> check_duplicate();
  std::optional<ExitCode> make_endpoints();
  void wait_for_sim_match(fdds::DataReader& state_reader);
  ExitCode fly();
  ExitCode finish(ExitCode code, const std::string& why);
  void publish_status(msgs::AgentState state);

  // ---- steps of a tick (caller holds `lock`) ----
  Next check_sim(std::unique_lock<std::mutex>& lock);
  void announce_from_state();
  void advance_tick();
  bool take_own_state(const TickAnnouncement& tick);
  void wait_for_news(std::unique_lock<std::mutex>& lock);
  Next wait_for_tick(const TickAnnouncement*& tick);
  Next exchange_rows(std::unique_lock<std::mutex>& lock, const TickAnnouncement& tick);
  Next exchange_poses(std::unique_lock<std::mutex>& lock);
  void apply_links(const TickAnnouncement& tick);
  Next decide_and_publish(std::unique_lock<std::mutex>& lock, const TickAnnouncement& tick);
  Next work_on_tick(std::unique_lock<std::mutex>& lock);

  // ---- listeners (Fast DDS threads) ----
  void on_scenario(const msgs::ScenarioInfo& info, const fdds::SampleInfo& si);
  void on_run_status(const msgs::RunStatus& st, const fdds::SampleInfo& si);
  void on_tick(const msgs::TickInfo& s, const fdds::SampleInfo& si);
  void on_tick_liveliness(const fdds::LivelinessChangedStatus& st);
  void on_state(const msgs::UavState& s, const fdds::SampleInfo& si);
  bool from_sim(std::uint64_t run, const fdds::SampleInfo& si, std::uint64_t SimTopicCounts::*count,
                const char* topic, int uav, std::int64_t tick);
  const char* tick_refusal(const TickAnnouncement& t) const;
  void on_distances(const msgs::TargetDistances& s, const fdds::SampleInfo& info);
  void on_pose(const msgs::Pose& s, const fdds::SampleInfo& info);

  // Logs the first kMaxRejectionsLogged rejections (what and from where). Caller holds m.
  void log_rejection(const char* topic, int uav, std::int64_t tick, const char* why) {
    if (rejections_logged >= kMaxRejectionsLogged) return;
    ++rejections_logged;
    log->warn("rejected a {} sample (uav_id {}, tick {}): {}{}", topic, uav, tick, why,
              rejections_logged == kMaxRejectionsLogged ? " (further rejections only counted)"
                                                        : "");
  }
  AgentStats stats_locked() const;
};

// ---------------------------------------------------------------- listeners

// The first ScenarioInfo of the expected run (any run without --run-id) pins its writer as
// the run's sim (agent/sim_trust.hpp); every other one is ignored (another run) or rejected.
void SwarmAgent::Impl::on_scenario(const msgs::ScenarioInfo& info, const fdds::SampleInfo& si) {
  std::lock_guard lock(m);
  const SenderKey from = sender_key(writer_participant(si));
  const bool first = !pin.pinned();
  switch (pin.offer_scenario(info.run_id(), from)) {
    case SimSource::kAccepted:
      if (!first) return;  // the pinned sim's ScenarioInfo again
      scenario_info = info;
      log->info("pinned the sim of run {:x}: participant {}{}", info.run_id(), describe(from),
                options.expected_run_id ? " (the run it was told to join)" : " (the first sim it heard)");
      cv.notify_all();
      return;
    case SimSource::kOtherRun: ++counters.other_run.scenario_info; return;
    case SimSource::kNotSim:
      ++counters.rejected_not_sim.scenario_info;
      log_rejection("ScenarioInfo", -1, -1, "not from the run's sim");
      return;
  }
}

// A sample of a sim topic is used only if it is the pinned sim's, of its run; counted apart
// otherwise (agent/sim_trust.hpp). Caller holds m.
bool SwarmAgent::Impl::from_sim(std::uint64_t run, const fdds::SampleInfo& si,
                                std::uint64_t SimTopicCounts::*count, const char* topic, int uav,
                                std::int64_t tick) {
  switch (pin.check(run, sender_key(writer_participant(si)))) {
    case SimSource::kAccepted: return true;
    case SimSource::kOtherRun: ++(counters.other_run.*count); return false;
    case SimSource::kNotSim:
      ++(counters.rejected_not_sim.*count);
      log_rejection(topic, uav, tick, "not from the run's sim");
      return false;
  }
  return false;
}

// The sim's owner table: rows and poses of UAV j only from the participant it names.
void SwarmAgent::Impl::on_run_status(const msgs::RunStatus& st, const fdds::SampleInfo& si) {
  std::lock_guard lock(m);
  if (!from_sim(st.run_id(), si, &SimTopicCounts::run_status, "RunStatus", -1, st.tick())) return;
  run_status = st;
  if (const std::size_t taken = inbox->set_owners(owners_from_msg(st)); taken > 0) {
    log->info("took {} held sample(s) of UAVs whose owner the sim named", taken);
  }
  cv.notify_all();
}

// Why a TickInfo of the sim is unusable (nullptr: it is usable): a tick outside the run, or a
// roster that is not a strictly increasing list of the scenario's UAVs.
const char* SwarmAgent::Impl::tick_refusal(const TickAnnouncement& t) const {
  if (t.tick < 0 || t.tick > last_tick) return "tick outside the run";
  const RosterCheck roster = check_roster(t.roster, known_ids);
  return roster == RosterCheck::kOk ? nullptr : to_string(roster);
}

void SwarmAgent::Impl::on_tick(const msgs::TickInfo& s, const fdds::SampleInfo& si) {
  std::lock_guard lock(m);
  if (!from_sim(s.run_id(), si, &SimTopicCounts::tick_info, "TickInfo", -1, s.tick())) return;
  const TickAnnouncement t = from_msg(s);
  if (const char* why = tick_refusal(t)) {
    ++counters.rejected_malformed;
    log_rejection("TickInfo", -1, t.tick, why);
    return;
  }
  last_sim_activity = Clock::now();
  // A TickInfo of the pinned sim is the sim alive, whatever order the lease callbacks come
  // in: after this process was stopped (SIGSTOP) the expiry could be delivered after the
  // sample that renewed the lease, and no "alive again" followed (seen once: the agent left
  // a living sim 1 s later, Faults.BriefStopIsALeaseFlapNotALoss).
  sim_not_alive_since.reset();
  ++counters.tick_infos_received;
  if (!t.finished) inbox->announce(t.tick);  // kept-early rows of that tick are due
  if (!t.finished && t.tick > last_announced) {
    last_announced = t.tick;
    last_roster = t.roster;
  }
  auto it = ticks.find(t.tick);
  if (it == ticks.end() || t.round > it->second.round || t.finished) ticks[t.tick] = t;
  while (ticks.size() > kMaxPendingTicks) ticks.erase(ticks.begin());
  cv.notify_all();
}

// A lease that expires and does not come back within kSimGraceLeases means the sim is gone.
// (A starved but living sim — 25 processes discovering each other on 2 cores — renews it.)
// Only the pinned sim's TickInfo writer counts (a stranger's writer may live or die).
void SwarmAgent::Impl::on_tick_liveliness(const fdds::LivelinessChangedStatus& st) {
  std::lock_guard lock(m);
  if (!pin.pinned() || sender_key(handle_participant(st.last_publication_handle)) != pin.sim()) return;
  const bool gone = st.not_alive_count_change > 0 ||
                    (st.alive_count_change < 0 && st.not_alive_count_change == 0);  // expired / deleted
  if (gone && !sim_not_alive_since) {
    sim_not_alive_since = Clock::now();
  } else if (st.alive_count_change > 0) {
    sim_not_alive_since.reset();
  }
  cv.notify_all();
}

void SwarmAgent::Impl::on_state(const msgs::UavState& s, const fdds::SampleInfo& si) {
  std::lock_guard lock(m);
  if (!from_sim(s.run_id(), si, &SimTopicCounts::uav_state, "UavState", s.uav_id(), s.tick())) return;
  const UavStateSample state = from_msg(s);
  if (state.uav_id != id) {
    ++counters.rejected_malformed;
    log_rejection("UavState", state.uav_id, state.tick, "another UAV's state on this agent's topic");
    return;
  }
  if (!all_finite(state.x, state.t)) {
    ++counters.rejected_nonfinite;
    log_rejection("UavState", state.uav_id, state.tick, "non-finite value");
    return;
  }
  if (state.tick < 0 || state.tick > last_tick) {
    ++counters.rejected_malformed;
    log_rejection("UavState", state.uav_id, state.tick, "tick outside the run");
    return;
  }
  last_sim_activity = Clock::now();
  ++counters.states_received;
  states[state.tick] = state;
  while (states.size() > kMaxPendingTicks) states.erase(states.begin());  // future ticks bounded
  if (!newest_state || state.tick > newest_state->tick) newest_state = state;
  cv.notify_all();
}

void SwarmAgent::Impl::on_distances(const msgs::TargetDistances& s, const fdds::SampleInfo& info) {
  std::lock_guard lock(m);
  if (s.run_id() != run_id) return;  // another run on this domain
  const GuidPrefix_t from = writer_participant(info);
  if (from == self) return;  // our own row, kept locally
  const RowSample row = from_msg(s);
  if (inbox->offer_row(row, sender_key(from)).verdict == Verdict::kAccepted) {
    age_rule->note_row(row);
    cv.notify_all();
  }
}

void SwarmAgent::Impl::on_pose(const msgs::Pose& s, const fdds::SampleInfo& info) {
  std::lock_guard lock(m);
  const GuidPrefix_t from = writer_participant(info);
  if (s.run_id() != run_id || from == self) return;
  if (inbox->offer_pose(from_msg(s), sender_key(from)).verdict == Verdict::kAccepted) {
    cv.notify_all();
  }
}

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

// ---------------------------------------------------------------- the ticks

// Stop requested, sim lost (TickInfo lease) or silent: kLeave; else kProceed.
SwarmAgent::Impl::Next SwarmAgent::Impl::check_sim(std::unique_lock<std::mutex>&) {
  if (stop.load()) return leave_with(kExitInterrupted, "stopped");
  if (sim_not_alive_since &&
      Clock::now() - *sim_not_alive_since > seconds(kSimGraceLeases * run->liveliness_lease_s)) {
    log->error("lost the sim (TickInfo liveliness expired); leaving");
    return leave_with(kExitFailure, "sim lost");
  }
  // Before tick 0 the sim is silent while it waits for every agent to join (up to its
  // --join-timeout, which the launcher gives the agents too): wait at least that long.
  const double limit_s = work.k < 0 ? std::max(options.sim_timeout_s, options.join_timeout_s)
                                    : options.sim_timeout_s;
  if (Clock::now() - last_sim_activity > seconds(limit_s)) {
    log->error("heard nothing from the sim for {} s; leaving", limit_s);
    return leave_with(kExitFailure, "sim silent");
  }
  return Next::kProceed;
}

// Realtime: an own state newer than every TickInfo (that TickInfo lost or late) announces
// its tick, with the roster of the newest TickInfo (MODEL.md §9: every tick is decided).
void SwarmAgent::Impl::announce_from_state() {
  if (!newest_state || last_announced < 0) return;  // before the first TickInfo: nothing to go by
  const std::int64_t k = newest_state->tick;
  if (k <= work.k || (!ticks.empty() && ticks.rbegin()->first >= k)) return;
  ticks[k] = TickAnnouncement{k, newest_state->t, 0, last_roster, false};
  inbox->announce(k);
  ++counters.ticks_from_state;
}

// Moves on to the newest tick the sim has announced (lockstep: the next one; realtime:
// possibly skipping ticks this agent was too slow for) and forgets older ones.
void SwarmAgent::Impl::advance_tick() {
  if (run->mode == RunMode::kRealtime) announce_from_state();
  if (ticks.empty() || ticks.rbegin()->first <= work.k) return;
  const bool lockstep = run->mode == RunMode::kLockstep;
  const std::int64_t next =
      lockstep && work.k >= 0 && ticks.count(work.k + 1) ? work.k + 1 : ticks.rbegin()->first;
  work = TickWork{};
  work.k = next;
  work.started = Clock::now();
  inbox->begin_tick(next);
  ticks.erase(ticks.begin(), ticks.lower_bound(next));
  states.erase(states.begin(), states.lower_bound(next));
}

// The TickInfo of the current tick, this UAV in its roster with a round not yet answered,
// and this UAV's state of the tick. kLeave when the run is over.
SwarmAgent::Impl::Next SwarmAgent::Impl::wait_for_tick(const TickAnnouncement*& tick) {
  const auto it = work.k >= 0 ? ticks.find(work.k) : ticks.end();
  if (it == ticks.end()) return Next::kWait;
  tick = &it->second;
  if (tick->finished) return leave_with(kExitOk, "run finished");
  const bool in_roster = std::binary_search(tick->roster.begin(), tick->roster.end(), id);
  if (in_roster) inbox->joined_roster();
  if (!in_roster || tick->round <= work.done_round) return Next::kWait;
  if (!work.own_state && !take_own_state(*tick)) return Next::kWait;
  return Next::kProceed;
}

// This UAV's state of tick k. Realtime: once kStateGraceFraction of dt has passed without it
// (lost or late), the newest older state stands for it (MODEL.md §9); false: wait.
bool SwarmAgent::Impl::take_own_state(const TickAnnouncement& tick) {
  if (const auto st = states.find(work.k); st != states.end()) {
    work.own_state = st->second;
    return true;
  }
  if (run->mode != RunMode::kRealtime || !newest_state || newest_state->tick > work.k) return false;
  const auto due = work.started + seconds(kStateGraceFraction * run->scenario.params.dt);
  if (Clock::now() < due) {
    work.wake_at = due;
    return false;
  }
  UavStateSample st = *newest_state;
  st.tick = work.k;
  st.t = tick.t;
  work.own_state = st;
  ++counters.stale_states_used;
  return true;
}

// Publishes this UAV's row once per tick, then builds the table: this UAV's row and the
// tick's row of every other roster member (realtime: the newest row of each, if any).
SwarmAgent::Impl::Next SwarmAgent::Impl::exchange_rows(std::unique_lock<std::mutex>& lock,
                                                       const TickAnnouncement& tick) {
  if (!work.row_sent) {
    work.own_row = core->own_row(work.own_state->t, work.own_state->x);
    msgs::TargetDistances td =
        to_msg(run_id, RowSample{work.k, *work.own_row, body_position(work.own_state->x)});
    lock.unlock();
    distances_writer->write(&td);
    lock.lock();
    work.row_sent = true;
    return Next::kAgain;  // re-check the inbox
  }
  work.table.clear();
  work.table.reserve(tick.roster.size());
  work.use = TableUse{};
  for (int member : tick.roster) {
    if (member == id) {
      work.table.push_back(*work.own_row);
    } else if (const DistanceRow* row = age_rule->row(*inbox, work.k, member, work.use)) {
      work.table.push_back(*row);
    } else if (run->mode == RunMode::kLockstep) {
      return Next::kWait;
    } else {
      work.use.complete = false;  // realtime: out of this decision's table (MODEL.md §9)
      ++work.use.missing;
    }
  }
  return Next::kProceed;
}

// Peers are symmetric: whoever needs this pose is a peer of this UAV, so the pose goes to
// this UAV's peers, and an agent with no peers publishes none. The writer is addressed ahead
// of need: to the UAVs that may become peers within kLeadTicks and to recent peers
// (PoseRecipients), so that a new recipient is matched before it waits. Then the peers' poses
// of the tick (realtime: the newest of each, if any).
SwarmAgent::Impl::Next SwarmAgent::Impl::exchange_poses(std::unique_lock<std::mutex>& lock) {
  const Eigen::Vector3d gamma = work.own_row->gamma;
  work.peers = core->pose_peers(work.table, gamma);
  if (!work.pose_sent) {
    work.pose_sent = true;  // this tick's pose step: addressing, and the pose if anyone needs it
    if (auto changed = addressing->update(work.k, work.table, gamma)) {
      std::vector<std::string> partitions;
      partitions.reserve(changed->size());
      for (int r : *changed) partitions.push_back(pose_partition(r));
      lock.unlock();
      try {
        node->set_partitions(*pose_writer, partitions);
      } catch (const std::exception& e) {
        log->error("cannot address its pose at tick {}: {}", work.k, e.what());
        lock.lock();
        return leave_with(kExitFailure, "DDS failure");
      }
      lock.lock();
      ++counters.pose_recipient_changes;
    }
    if (!work.peers.empty()) {
      counters.poses_needed += work.peers.size();
      msgs::Pose pose = to_pose(run_id, work.k, id, work.own_state->x, gamma);
      lock.unlock();
      pose_writer->write(&pose);
      lock.lock();
      return Next::kAgain;
    }
  }
  work.neighbours.clear();
  work.neighbours.reserve(work.peers.size());
  for (int p : work.peers) {
    if (const NeighbourBody* body = age_rule->pose(*inbox, work.k, p)) {
      work.neighbours.push_back(*body);
    } else if (run->mode == RunMode::kLockstep) {
      return Next::kWait;
    }
  }
  return Next::kProceed;
}

// Emulated links (MODEL.md §10): the wire brought the tick's rows (lockstep: every roster
// member's; realtime: the newest of each) and the pose peers' poses; the filter decides what
// of them this UAV hears, and the table and neighbours become what it heard, under the age
// rule. Once per tick: a later round of the tick (a smaller roster) rebuilds from the same.
void SwarmAgent::Impl::apply_links(const TickAnnouncement& tick) {
  const std::int64_t k = work.k;
  if (!work.links_applied) {
    work.links_applied = true;
    link_filter->note_own_body(k, body_position(work.own_state->x));
    for (int member : tick.roster) {
      const RowSample* row = member == id ? nullptr : inbox->row_sample(k, member);
      if (row != nullptr) link_filter->offer_row(row->row, row->tick, row->body);
      const NeighbourBody* pose = member == id ? nullptr : inbox->pose(k, member);
      if (pose == nullptr) continue;
      const std::int64_t sent = run->mode == RunMode::kLockstep ? k : inbox->newest_pose_tick(member);
      // Lockstep: only the pose peers' poses, which every agent waits for (another that
      // happens to be here already would make the table depend on timing).
      if (run->mode == RunMode::kRealtime ||
          std::binary_search(work.peers.begin(), work.peers.end(), member)) {
        link_filter->offer_pose(*pose, sent);
      }
    }
    link_filter->begin_tick(k);
  }
  link_filter->table(k, *work.own_row, tick.roster, work.table, work.use);
  link_filter->neighbours(k, work.neighbours);
}

// Calls the policy and publishes Control(k, round).
SwarmAgent::Impl::Next SwarmAgent::Impl::decide_and_publish(std::unique_lock<std::mutex>& lock,
                                                            const TickAnnouncement& tick) {
  std::sort(work.table.begin(), work.table.end(),
            [](const DistanceRow& a, const DistanceRow& b) { return a.uav_id < b.uav_id; });
  const std::int32_t round = tick.round;
  lock.unlock();
  TickContext ctx;
  ctx.tick = work.k;
  ctx.t = work.own_state->t;
  ctx.scenario = &run->scenario;
  ctx.uav_id = id;
  ctx.state = work.own_state->x;
  ctx.table = work.table;
  ctx.neighbours = work.neighbours;
  TickOutput out;
  try {
    out = policy(ctx);
  } catch (const std::exception& e) {
    log->error("policy failed at tick {}: {}", work.k, e.what());
    lock.lock();
    return leave_with(kExitFailure, "policy failed");
  }
  ControlSample sample;
  sample.uav_id = id;
  sample.tick = work.k;
  sample.round = round;
  sample.u = out.u;
  sample.assigned_target = out.assigned_target;
  sample.assignment_digest = out.assignment_digest;
  sample.table_rows = static_cast<std::int32_t>(work.use.rows);
  sample.table_missing = static_cast<std::int32_t>(work.use.missing);
  sample.table_age_sum = static_cast<std::int32_t>(work.use.age_sum);
  sample.table_age_max = static_cast<std::int32_t>(work.use.age_max);
  if (link_filter) sample.table_assignment = out.assignment;
  msgs::Control c = to_msg(run_id, sample);
  control_writer->write(&c);
  keeper->note_write(control_writer);
  lock.lock();
  work.done_round = round;
  ++counters.ticks;
  counters.tables.add(work.use.complete, work.use.rows, work.use.age_sum, work.use.age_max);
  return Next::kProceed;
}

// One pass over the current tick: as far as the inbox allows.
SwarmAgent::Impl::Next SwarmAgent::Impl::work_on_tick(std::unique_lock<std::mutex>& lock) {
  const TickAnnouncement* tick = nullptr;
  if (const Next n = wait_for_tick(tick); n != Next::kProceed) return n;
  const TickAnnouncement current = *tick;  // the map may change while the lock is released
  if (const Next n = exchange_rows(lock, current); n != Next::kProceed) return n;
  if (const Next n = exchange_poses(lock); n != Next::kProceed) return n;
  if (link_filter) apply_links(current);
  return decide_and_publish(lock, current);
}

ExitCode SwarmAgent::Impl::fly() {
  std::unique_lock lock(m);
  while (true) {
    Next next = check_sim(lock);
    if (next == Next::kProceed) {
      advance_tick();
      next = work_on_tick(lock);
    }
    if (next == Next::kLeave) {
      lock.unlock();
      return finish(leave.code, leave.why);
    }
    if (next == Next::kWait) wait_for_news(lock);
  }
}

// Until a listener notifies, kInboxPoll passes, or the tick's wake-up time (realtime) comes.
void SwarmAgent::Impl::wait_for_news(std::unique_lock<std::mutex>& lock) {
  const auto poll = Clock::now() + kInboxPoll;
  const auto until = work.wake_at ? std::min(*work.wake_at, poll) : poll;
  work.wake_at.reset();
  cv.wait_until(lock, until);
}

// ---------------------------------------------------------------- SwarmAgent

SwarmAgent::SwarmAgent(AgentOptions options, PolicyFactory policy_factory)
    : options_(std::move(options)), factory_(std::move(policy_factory)) {}

SwarmAgent::~SwarmAgent() {
  if (impl_ && impl_->keeper) {
    // The keeper must stop asserting before the writers go.
    impl_->keeper.reset();
  }
}

AgentStats SwarmAgent::stats() const {
  if (!impl_) return {};
  std::lock_guard lock(impl_->m);
  return impl_->stats_locked();
}

int SwarmAgent::run() {
  impl_ = std::make_unique<Impl>(options_, stop_);
  Impl& s = *impl_;
  if (auto code = s.join(factory_)) return *code;
  if (auto code = s.check_duplicate()) return *code;
  if (auto code = s.make_endpoints()) return *code;
  return s.fly();
}

}  // namespace swarm::middleware
