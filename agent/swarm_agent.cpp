#include "agent/swarm_agent.hpp"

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

#include "middleware/dds_node.hpp"
#include "middleware/liveliness_keeper.hpp"
#include "agent/duplicate_check.hpp"
#include "agent/pose_addressing.hpp"
#include "agent/pose_recipients.hpp"
#include "agent/tick_window.hpp"
#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"

namespace swarm::middleware {

namespace fdds = eprosima::fastdds::dds;
namespace msgs = swarm::msgs;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::rtps::GuidPrefix_t;

PolicyFactory stock_policy() {
  return [](const Scenario& scenario, int uav_id) -> Policy {
    auto core = std::make_shared<AgentCore>(scenario, uav_id);
    return [core](const TickContext& ctx) {
      const AgentCore::Decision d = core->decide(ctx.t, ctx.state, ctx.table, ctx.neighbours);
      return TickOutput{d.guidance.control.u, d.guidance.target_index,
                        assignment_digest(d.assignment)};
    };
  };
}

namespace {

// How long the sim's TickInfo liveliness may stay lost before the agent leaves, in leases
// (1 s at the 0.5 s lease of small swarms).
constexpr double kSimGraceLeases = 2.0;

bool all_finite(std::initializer_list<double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

struct SwarmAgent::Impl {
  explicit Impl(const AgentOptions& o) : options(o) {}

  const AgentOptions& options;
  std::mutex m;
  std::condition_variable cv;

  // ---- inbox (guarded by m) ----
  std::optional<msgs::ScenarioInfo> scenario_info;
  GuidPrefix_t scenario_from;  // the participant that wrote scenario_info
  std::map<std::int64_t, msgs::TickInfo> ticks;  // latest round of each tick
  std::map<std::int64_t, msgs::UavState> states;
  std::map<std::int64_t, std::map<int, DistanceRow>> rows;
  std::map<std::int64_t, std::map<int, NeighbourBody>> poses;
  std::map<int, DistanceRow> latest_rows;        // realtime: newest row per UAV
  std::map<int, NeighbourBody> latest_poses;     // realtime: newest pose per peer
  std::map<int, std::int64_t> latest_row_tick, latest_pose_tick;
  bool sim_lost = false;
  std::optional<Clock::time_point> sim_not_alive_since;  // TickInfo writer's lease expired
  bool duplicate_seen = false;
  // The sim's latest RunStatus (the duplicate check) and the participant that may write it.
  std::optional<msgs::RunStatus> run_status;
  GuidPrefix_t sim_participant;  // the writer of the ScenarioInfo this agent joined
  std::map<int, GuidPrefix_t> owners;  // uav id -> participant of its READY agent
  // Rows and poses refused because another participant owned their uav id: kept (a few per
  // sender) in case that sender's READY is still on its way — a restarted agent's first row
  // can overtake its AgentStatus (different topics are not ordered), and a row refused for
  // good stalls the lockstep tick forever (seen once in 7 ASan runs of the restart test).
  struct Held {
    std::vector<msgs::TargetDistances> rows;
    std::vector<msgs::Pose> poses;
  };
  std::map<GuidPrefix_t, Held> held_from_non_owner;
  static constexpr std::size_t kMaxHeldPerSender = 8;
  // Rows and poses ahead of the newest TickInfo (TickWindow kEarly): kept until the sim
  // announces their tick, then validated again. Why: topics are not ordered, and a
  // (re)joining agent receives each writer's history separately — seen: a restarted agent
  // got the rows of ticks 2604-2605 before the TickInfo of 2603-2605, refused them as
  // "future", and the swarm stalled at tick 2605 for good (a reliable sample refused is
  // never sent again); and, under load, rows of 2219-2220 while its newest TickInfo was
  // ~2150 (3 of 5 restarts stalled before the window was lifted until the agent is in a
  // roster).
  struct Early {
    std::vector<std::pair<msgs::TargetDistances, GuidPrefix_t>> rows;
    std::vector<std::pair<msgs::Pose, GuidPrefix_t>> poses;
  };
  Early early;
  static constexpr std::size_t kMaxEarly = 512;  // per kind; the oldest is dropped (counted)
  AgentStats stats;
  TickWindow window;  // current / newest announced tick, in a roster yet (mode: set on join)
  Clock::time_point last_sim_activity = Clock::now();

  // ---- run constants (set once the scenario is known, before endpoints exist) ----
  std::uint64_t run_id = 0;
  std::optional<Scenario> scenario;
  std::set<int> known_ids;
  std::size_t num_targets = 0;
  RunMode mode = RunMode::kLockstep;
  GuidPrefix_t self;

  // Listeners outlive the node (declared first, destroyed last).
  SampleListener<msgs::ScenarioInfo> scenario_listener;
  SampleListener<msgs::TickInfo> tick_listener;
  SampleListener<msgs::UavState> state_listener;
  SampleListener<msgs::TargetDistances> distances_listener;
  SampleListener<msgs::Pose> pose_listener;
  SampleListener<msgs::AgentStatus> status_listener;
  SampleListener<msgs::RunStatus> run_status_listener;
  std::unique_ptr<DdsNode> node;
  std::unique_ptr<LivelinessKeeper> keeper;
  fdds::DataWriter* distances_writer = nullptr;
  fdds::DataWriter* pose_writer = nullptr;
  fdds::DataWriter* control_writer = nullptr;
  fdds::DataWriter* status_writer = nullptr;

  // What is being validated, for the log line of a rejection.
  const char* sample_topic = "";
  int sample_uav = 0;
  std::int64_t sample_tick = 0;
  std::uint64_t rejections_logged = 0;
  static constexpr std::uint64_t kMaxRejectionsLogged = 20;

  void validating(const char* topic, int uav, std::int64_t tick) {
    sample_topic = topic;
    sample_uav = uav;
    sample_tick = tick;
  }
  // Counts a rejection and logs the first kMaxRejectionsLogged of them (what and from where).
  void reject(std::uint64_t& counter, const char* why) {
    ++counter;
    if (rejections_logged < kMaxRejectionsLogged) {
      ++rejections_logged;
      spdlog::warn("[agent {}] rejected a {} sample (uav_id {}, tick {}): {}{}", options.uav_id,
                   sample_topic, sample_uav, sample_tick, why,
                   rejections_logged == kMaxRejectionsLogged ? " (further rejections only counted)"
                                                             : "");
    }
  }

  // Tick-range rule for per-tick samples (agent/tick_window.hpp).
  enum class TickCheck { kOk, kRejected, kEarly };
  TickCheck tick_check(std::int64_t tick) {
    switch (window.classify(tick)) {
      case TickVerdict::kOk: return TickCheck::kOk;
      case TickVerdict::kEarly: return TickCheck::kEarly;
      case TickVerdict::kStale: reject(stats.rejected_stale_tick, "stale tick"); break;
      case TickVerdict::kFuture: reject(stats.rejected_future_tick, "future tick"); break;
      case TickVerdict::kInvalid: break;  // not counted: never written by a sane peer
    }
    return TickCheck::kRejected;
  }
  bool early_sample = false;  // set by tick_accepted: the last sample checked was early
  bool tick_accepted(std::int64_t tick) {
    const TickCheck c = tick_check(tick);
    early_sample = c == TickCheck::kEarly;
    return c == TickCheck::kOk;
  }
  template <class Sample>
  void keep_early(std::vector<std::pair<Sample, GuidPrefix_t>>& kept, const Sample& s,
                  const GuidPrefix_t& from) {
    if (kept.size() >= kMaxEarly) {
      validating(sample_topic, kept.front().first.uav_id(), kept.front().first.tick());
      reject(stats.rejected_future_tick, "future tick (no TickInfo came for it)");
      kept.erase(kept.begin());
    }
    kept.emplace_back(s, from);
  }
  // The sim announced a newer tick: validate again what was kept for it.
  void retry_early() {
    const std::int64_t newest = window.newest_usable();
    Early kept = std::move(early);
    early = {};
    for (const auto& [row, from] : kept.rows) {
      if (row.tick() <= newest) {
        on_distances_from(row, from);
      } else {
        early.rows.emplace_back(row, from);
      }
    }
    for (const auto& [pose, from] : kept.poses) {
      if (pose.tick() <= newest) {
        on_pose_from(pose, from);
      } else {
        early.poses.emplace_back(pose, from);
      }
    }
  }
  bool id_ok(int id) {
    if (known_ids.count(id) == 0) {
      reject(stats.rejected_unknown_id, "unknown uav id");
      return false;
    }
    return true;
  }
  // Rows and poses of UAV j count only from the participant that announced itself READY
  // as j's agent (AgentStatus). Its READY normally arrives long before its first row; should
  // a row overtake it (different topics are not ordered), the row is accepted.
  bool owner_ok(int id, const GuidPrefix_t& from) {
    const auto it = owners.find(id);
    if (it != owners.end() && it->second != from) {
      reject(stats.rejected_not_owner, "not from the owner of that uav id");
      return false;
    }
    return true;
  }
  template <class Sample>
  void hold(std::vector<Sample>& held, const Sample& sample) {
    if (held.size() >= kMaxHeldPerSender) held.erase(held.begin());
    held.push_back(sample);
  }
  // `participant` just became the owner of `uav`: what it sent before is taken now.
  void take_held_from(const GuidPrefix_t& participant, int uav) {
    const auto it = held_from_non_owner.find(participant);
    if (it == held_from_non_owner.end()) return;
    Held held = std::move(it->second);
    held_from_non_owner.erase(it);
    std::size_t taken = 0;
    for (const auto& r : held.rows) {
      if (r.uav_id() == uav) {
        taken += accept_distances(r, participant) ? 1 : 0;
      } else {
        hold(held_from_non_owner[participant].rows, r);
      }
    }
    for (const auto& p : held.poses) {
      if (p.uav_id() == uav) {
        taken += accept_pose(p, participant) ? 1 : 0;
      } else {
        hold(held_from_non_owner[participant].poses, p);
      }
    }
    if (taken > 0) {
      spdlog::info("[agent {}] took {} sample(s) uav {}'s new agent sent before its READY",
                   options.uav_id, taken, uav);
    }
  }

  void on_distances(const msgs::TargetDistances& s, const fdds::SampleInfo& info) {
    std::lock_guard lock(m);
    if (s.run_id() != run_id) return;  // another run on this domain
    const GuidPrefix_t from = writer_participant(info);
    if (from == self) return;  // our own row, kept locally
    on_distances_from(s, from);
  }
  // A row from participant `from`: accepted, kept (early, or its sender's READY still to
  // come) or rejected. Caller holds m.
  void on_distances_from(const msgs::TargetDistances& s, const GuidPrefix_t& from) {
    take_or_keep(s, from, &Impl::accept_distances, early.rows, &Held::rows);
  }
  // Accepts `s` (`accept`), or keeps it: until its tick is announced (early), or until its
  // sender's READY arrives (refused as not from the owner). Caller holds m.
  template <class Sample>
  void take_or_keep(const Sample& s, const GuidPrefix_t& from,
                    bool (Impl::*accept)(const Sample&, const GuidPrefix_t&),
                    std::vector<std::pair<Sample, GuidPrefix_t>>& early_kept,
                    std::vector<Sample> Held::*held_kind) {
    const std::uint64_t refused_before = stats.rejected_not_owner;
    early_sample = false;
    if ((this->*accept)(s, from)) return;
    if (early_sample) {
      keep_early(early_kept, s, from);
    } else if (stats.rejected_not_owner != refused_before && not_owner_of(s.uav_id(), from)) {
      hold(held_from_non_owner[from].*held_kind, s);
    }
  }
  // True when another participant than `from` owns `uav` (and it is not this agent's id).
  bool not_owner_of(int uav, const GuidPrefix_t& from) const {
    const auto it = owners.find(uav);
    return uav != options.uav_id && it != owners.end() && it->second != from &&
           known_ids.count(uav) != 0;
  }
  // Validates and stores a row; false if it was rejected. Caller holds m.
  bool accept_distances(const msgs::TargetDistances& s, const GuidPrefix_t& from) {
    validating("TargetDistances", s.uav_id(), s.tick());
    // Content first, then who sent it: every kind of bad sample is counted as what it is.
    if (!id_ok(s.uav_id())) return false;
    if (s.distances().size() != num_targets) {
      reject(stats.rejected_malformed, "wrong number of distances");
      return false;
    }
    bool finite = all_finite({s.gamma_x(), s.gamma_y(), s.gamma_z()});
    bool negative = false;
    for (double d : s.distances()) {
      finite = finite && std::isfinite(d);
      negative = negative || d < 0.0;
    }
    if (!finite) {
      reject(stats.rejected_nonfinite, "non-finite value");
      return false;
    }
    if (negative) {
      reject(stats.rejected_malformed, "negative distance");
      return false;
    }
    if (!tick_accepted(s.tick())) return false;
    if (s.uav_id() == options.uav_id) {  // someone else speaking for this UAV
      reject(stats.rejected_not_owner, "not from the owner of that uav id");
      return false;
    }
    if (!owner_ok(s.uav_id(), from)) return false;
    ++stats.rows_received;
    DistanceRow row{s.uav_id(), s.inside_area(), {s.gamma_x(), s.gamma_y(), s.gamma_z()},
                    s.distances()};
    if (mode == RunMode::kRealtime) {
      if (s.tick() >= latest_row_tick[s.uav_id()]) {
        latest_row_tick[s.uav_id()] = s.tick();
        latest_rows[s.uav_id()] = row;
      }
    } else {
      rows[s.tick()][s.uav_id()] = std::move(row);
    }
    cv.notify_all();
    return true;
  }

  void on_pose(const msgs::Pose& s, const fdds::SampleInfo& info) {
    std::lock_guard lock(m);
    const GuidPrefix_t from = writer_participant(info);
    if (s.run_id() != run_id || from == self) return;
    on_pose_from(s, from);
  }
  // As on_distances_from, for a pose. Caller holds m.
  void on_pose_from(const msgs::Pose& s, const GuidPrefix_t& from) {
    take_or_keep(s, from, &Impl::accept_pose, early.poses, &Held::poses);
  }
  // Validates and stores a pose; false if it was rejected or a replay. Caller holds m.
  bool accept_pose(const msgs::Pose& s, const GuidPrefix_t& from) {
    validating("Pose", s.uav_id(), s.tick());
    if (!id_ok(s.uav_id())) return false;
    if (s.uav_id() == options.uav_id) {  // someone else speaking for this UAV
      reject(stats.rejected_not_owner, "not from the owner of that uav id");
      return false;
    }
    if (!all_finite({s.rx(), s.ry(), s.rz(), s.theta(), s.v(), s.vz(), s.gamma_x(), s.gamma_y(),
                     s.gamma_z()})) {
      reject(stats.rejected_nonfinite, "non-finite value");
      return false;
    }
    // A lockstep Pose writer is TRANSIENT_LOCAL: when this agent becomes one of its
    // recipients (a partition change) it is sent the writer's history, whose older ticks are
    // a replay, not an error.
    const auto owner = owners.find(s.uav_id());
    if (mode == RunMode::kLockstep && window.current_tick >= 0 && s.tick() < window.current_tick &&
        owner != owners.end() && owner->second == from) {
      ++stats.poses_replayed;
      return false;
    }
    if (!tick_accepted(s.tick())) return false;
    if (!owner_ok(s.uav_id(), from)) return false;
    ++stats.poses_received;
    NeighbourBody body{s.uav_id(), {s.rx(), s.ry(), s.rz()}, {s.gamma_x(), s.gamma_y(), s.gamma_z()}};
    if (mode == RunMode::kRealtime) {
      if (s.tick() >= latest_pose_tick[s.uav_id()]) {
        latest_pose_tick[s.uav_id()] = s.tick();
        latest_poses[s.uav_id()] = body;
      }
    } else {
      poses[s.tick()][s.uav_id()] = body;
    }
    cv.notify_all();
    return true;
  }

  void on_state(const msgs::UavState& s, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    if (s.run_id() != run_id) return;
    validating("UavState", s.uav_id(), s.tick());
    if (s.uav_id() != options.uav_id) {
      reject(stats.rejected_malformed, "another UAV's state on this agent's topic");
      return;
    }
    if (!all_finite({s.t(), s.rx(), s.ry(), s.theta(), s.v(), s.omega(), s.rz(), s.vz()})) {
      reject(stats.rejected_nonfinite, "non-finite value");
      return;
    }
    last_sim_activity = Clock::now();
    ++stats.states_received;
    states[s.tick()] = s;
    cv.notify_all();
  }

  void on_tick(const msgs::TickInfo& s, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    if (s.run_id() != run_id) return;
    last_sim_activity = Clock::now();
    ++stats.tick_infos_received;
    if (!s.finished() && s.tick() > window.announced_tick) {
      window.announced_tick = s.tick();
      retry_early();
    }
    auto it = ticks.find(s.tick());
    if (it == ticks.end() || s.round() > it->second.round() || s.finished()) ticks[s.tick()] = s;
    cv.notify_all();
  }
};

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
  return impl_->stats;
}

int SwarmAgent::run() {
  impl_ = std::make_unique<Impl>(options_);
  Impl& s = *impl_;
  const int id = options_.uav_id;
  const std::string who = "[agent " + std::to_string(id) + "]";
  try {
    s.node = std::make_unique<DdsNode>("swarm-agent-" + std::to_string(id), options_.transport);
  } catch (const std::exception& e) {
    spdlog::error("{} cannot join the swarm: {}", who, e.what());
    return kAgentError;
  }
  s.self = s.node->guid_prefix();
  spdlog::info("{} joining domain {} ({})", who, options_.transport.domain_id,
               describe(options_.transport));
  if (auto warning = ephemeral_port_warning(options_.transport)) spdlog::warn("{} {}", who, *warning);

  // 1. The scenario (TRANSIENT_LOCAL: also for an agent started after the sim).
  s.scenario_listener.on_sample = [&s](const msgs::ScenarioInfo& info, const fdds::SampleInfo& si) {
    std::lock_guard lock(s.m);
    s.scenario_info = info;
    s.scenario_from = writer_participant(si);
    s.cv.notify_all();
  };
  const QosSizing one{1, RunMode::kLockstep, 8};
  msgs::ScenarioInfo info;  // the run this agent joins
  fdds::DataReader* scenario_reader =
      s.node->make_reader(TopicId::kScenarioInfo, one, &s.scenario_listener);
  {
    std::unique_lock lock(s.m);
    const auto deadline = Clock::now() + std::chrono::duration<double>(options_.join_timeout_s);
    while (!s.scenario_info && !stop_.load() && Clock::now() < deadline) {
      s.cv.wait_for(lock, std::chrono::milliseconds(50));
    }
    if (stop_.load()) return kAgentStopped;
    if (!s.scenario_info) {
      spdlog::error("{} no sim published a scenario on domain {} within {} s", who,
                    options_.transport.domain_id, options_.join_timeout_s);
      return kAgentError;
    }
    info = *s.scenario_info;
    s.sim_participant = s.scenario_from;  // the sim of that run (its RunStatus counts)
  }
  try {
    s.scenario = parse_scenario(info.scenario_yaml(), "ScenarioInfo(" + info.name() + ")");
    s.mode = parse_run_mode(info.mode());
    s.window.lockstep = s.mode == RunMode::kLockstep;
    if (!(info.liveliness_lease_s() > 0.0) || !(info.liveliness_lease_s() <= 3600.0)) {
      throw std::invalid_argument("liveliness lease " + std::to_string(info.liveliness_lease_s()) +
                                  " s is not in (0, 3600]");
    }
  } catch (const std::exception& e) {
    spdlog::error("{} the sim's scenario is unusable: {}", who, e.what());
    return kAgentError;
  }
  const Scenario& scenario = *s.scenario;
  Policy policy;
  try {
    policy = factory_(scenario, id);
  } catch (const std::exception& e) {
    spdlog::error("{} cannot fly in scenario {}: {}", who, scenario.name, e.what());
    return kAgentError;
  }
  AgentCore core(scenario, id);  // own row and pose peers: protocol, not policy
  PoseAddressing addressing(core);
  {
    std::lock_guard lock(s.m);
    s.run_id = info.run_id();
    for (const UavSpec& u : scenario.uavs) s.known_ids.insert(u.id);
    s.num_targets = scenario.targets.size();
  }
  const double lease_s = info.liveliness_lease_s();
  QosSizing sizing{static_cast<int>(scenario.uavs.size()), s.mode, 8};
  sizing.liveliness_lease_s = lease_s;

  // 2. Is an agent with this id already live? (AgentStatus is TRANSIENT_LOCAL with a lease.)
  s.status_listener.on_sample = [&s, id](const msgs::AgentStatus& st, const fdds::SampleInfo& si) {
    std::lock_guard lock(s.m);
    if (st.run_id() == s.run_id && st.state() == msgs::AGENT_READY) {
      s.owners[st.uav_id()] = writer_participant(si);  // the latest READY agent of that UAV
      s.take_held_from(writer_participant(si), st.uav_id());
    }
    if (st.uav_id() == id && st.run_id() == s.run_id && writer_participant(si) != s.self &&
        st.state() == msgs::AGENT_READY &&
        si.instance_state == fdds::ALIVE_INSTANCE_STATE) {
      s.duplicate_seen = true;
      s.cv.notify_all();
    }
  };
  // The sim's RunStatus: which UAVs it counts as live (only the sim of this run may say).
  s.run_status_listener.on_sample = [&s](const msgs::RunStatus& st, const fdds::SampleInfo& si) {
    std::lock_guard lock(s.m);
    if (st.run_id() != s.run_id || writer_participant(si) != s.sim_participant) return;
    s.run_status = st;
    s.cv.notify_all();
  };
  // TickInfo before the check: it matches while the check runs.
  s.tick_listener.on_sample = [&s](const msgs::TickInfo& t, const fdds::SampleInfo& i) { s.on_tick(t, i); };
  // A lease that expires and does not come back within kSimGraceLeases means the sim is gone.
  // (A starved but living sim — 25 processes discovering each other on 2 cores — renews it.)
  s.tick_listener.on_liveliness = [&s](const fdds::LivelinessChangedStatus& st) {
    std::lock_guard lock(s.m);
    if (st.alive_count == 0 && st.not_alive_count_change > 0) {
      s.sim_not_alive_since = Clock::now();
    } else if (st.alive_count > 0) {
      s.sim_not_alive_since.reset();
    }
    s.cv.notify_all();
  };
  try {
    s.node->make_reader(TopicId::kAgentStatus, sizing, &s.status_listener);
    s.node->make_reader(TopicId::kRunStatus, one, &s.run_status_listener);
    s.node->make_reader(TopicId::kTickInfo, sizing, &s.tick_listener);
  } catch (const std::exception& e) {
    spdlog::error("{} cannot create its DDS endpoints: {}", who, e.what());
    return kAgentError;
  }
  {
    // agent/duplicate_check.hpp: (a) another participant's READY for this id, or (b) the
    // sim's RunStatus still counting a live agent for it once a dead one would have been
    // dropped. A restarted agent whose predecessor died waits here until the sim has
    // declared that one lost.
    const auto start = Clock::now();
    auto after = [start](double seconds) {
      return start + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(seconds));
    };
    const DuplicateDeadlines deadlines{after(options_.duplicate_check_s),
                                       after(1.6 * lease_s + 0.2),  // lease + 0.6 lease + margin
                                       after(options_.join_timeout_s)};
    std::unique_lock lock(s.m);
    DuplicateVerdict verdict;
    while (!stop_.load()) {
      DuplicateEvidence evidence;
      evidence.uav_id = id;
      evidence.ready_seen = s.duplicate_seen;
      if (s.run_status) {
        switch (s.run_status->phase()) {
          case msgs::RUN_GATHERING: evidence.phase = RunPhaseSeen::kGathering; break;
          case msgs::RUN_RUNNING: evidence.phase = RunPhaseSeen::kRunning; break;
          case msgs::RUN_FINISHED: evidence.phase = RunPhaseSeen::kFinished; break;
        }
        const auto& live = s.run_status->live_uavs();
        evidence.live_in_status = std::find(live.begin(), live.end(), id) != live.end();
      }
      verdict = judge_duplicate(evidence, deadlines, Clock::now());
      if (verdict.kind != DuplicateVerdict::Kind::kWait) break;
      s.cv.wait_for(lock, std::chrono::milliseconds(20));
    }
    if (stop_.load()) return kAgentStopped;
    if (verdict.kind == DuplicateVerdict::Kind::kRefuse) {
      spdlog::error("{} refused: an agent with uav id {} is already live in run {:x} ({})", who,
                    id, s.run_id, verdict.why);
      return kAgentDuplicate;
    }
    spdlog::debug("{} no other agent flies uav {}: {}", who, id, verdict.why);
  }

  // 3. Endpoints of the tick protocol.
  s.state_listener.on_sample = [&s](const msgs::UavState& t, const fdds::SampleInfo& i) { s.on_state(t, i); };
  s.distances_listener.on_sample = [&s](const msgs::TargetDistances& t, const fdds::SampleInfo& i) {
    s.on_distances(t, i);
  };
  s.pose_listener.on_sample = [&s](const msgs::Pose& t, const fdds::SampleInfo& i) { s.on_pose(t, i); };
  try {
    s.distances_writer = s.node->make_writer(TopicId::kTargetDistances, sizing);
    // Addressed from the start to the pose peers of the scenario's initial states (known
    // to every agent): the matching then happens during the join, not as a stall of tick
    // 0 (measured: a recipient matched after the write waited for the 0.1 s heartbeat).
    std::vector<std::string> partitions;
    for (int p : addressing.initial_recipients()) partitions.push_back(pose_partition(p));
    s.pose_writer = s.node->make_partitioned_writer(TopicId::kPose, sizing, partitions);
    s.control_writer = s.node->make_writer(TopicId::kControl, sizing);
    s.status_writer = s.node->make_writer(TopicId::kAgentStatus, sizing);
    s.node->make_reader(TopicId::kUavState, sizing, &s.state_listener,
                        get_uav_state_topic(s.node->participant(), id, sizing));
    s.node->make_reader(TopicId::kTargetDistances, sizing, &s.distances_listener);
    s.node->make_partitioned_reader(TopicId::kPose, sizing, &s.pose_listener,
                                    {pose_partition(id)});
  } catch (const std::exception& e) {
    spdlog::error("{} cannot create its DDS endpoints: {}", who, e.what());
    return kAgentError;
  }
  (void)scenario_reader;
  s.keeper = std::make_unique<LivelinessKeeper>(lease_s * kLivelinessPeriodFraction);
  s.keeper->add(s.control_writer);
  s.keeper->add(s.status_writer);

  auto publish_status = [&](msgs::AgentState state) {
    msgs::AgentStatus st;
    st.uav_id(id);
    st.run_id(s.run_id);
    st.state(state);
    st.pid(static_cast<int32_t>(::getpid()));
    {
      std::lock_guard lock(s.m);
      st.rejected_samples(s.stats.rejected_total());
    }
    s.status_writer->write(&st);
  };
  {
    std::lock_guard lock(s.m);
    s.last_sim_activity = Clock::now();
  }
  publish_status(msgs::AGENT_READY);
  spdlog::info("{} joined run {:x}: scenario {} ({} UAVs, {} targets), {}", who, s.run_id,
               scenario.name, scenario.uavs.size(), scenario.targets.size(), info.mode());

  auto finish = [&](int code, const std::string& why) {
    if (code != kAgentDone) publish_status(msgs::AGENT_LEAVING);
    const AgentStats st = stats();
    spdlog::info(
        "{} {}: {} ticks, rejected {} (nonfinite {}, unknown id {}, stale tick {}, future tick "
        "{}, malformed {}, not owner {})",
        who, why, st.ticks, st.rejected_total(), st.rejected_nonfinite, st.rejected_unknown_id,
        st.rejected_stale_tick, st.rejected_future_tick, st.rejected_malformed,
        st.rejected_not_owner);
    spdlog::info(
        "{} received: tick infos {}, states {}, rows {}, poses {} (+{} replayed); poses needed "
        "{}; pose recipient changes {}",
        who, st.tick_infos_received, st.states_received, st.rows_received, st.poses_received,
        st.poses_replayed, st.poses_needed, st.pose_recipient_changes);
    s.keeper.reset();
    return code;
  };

  // 4. The ticks.
  std::int64_t k = -1;           // tick being worked on
  std::int32_t done_round = -1;  // round of k whose Control was published
  bool row_sent = false;
  bool pose_sent = false;
  std::optional<DistanceRow> own_row;
  std::optional<msgs::UavState> own_state;
  const auto sim_timeout = std::chrono::duration<double>(options_.sim_timeout_s);
  const auto join_timeout = std::chrono::duration<double>(options_.join_timeout_s);

  std::unique_lock lock(s.m);
  while (true) {
    if (stop_.load()) return lock.unlock(), finish(kAgentStopped, "stopped");
    if (s.sim_not_alive_since &&
        Clock::now() - *s.sim_not_alive_since >
            std::chrono::duration<double>(kSimGraceLeases * lease_s)) {
      s.sim_lost = true;
    }
    if (s.sim_lost) {
      lock.unlock();
      spdlog::error("{} lost the sim (TickInfo liveliness expired); leaving", who);
      return finish(kAgentError, "sim lost");
    }
    // Before tick 0 the sim is silent while it waits for every agent to join (up to its
    // --join-timeout, which the launcher gives the agents too): wait at least that long.
    const auto silence_limit = k < 0 ? std::max(sim_timeout, join_timeout) : sim_timeout;
    if (Clock::now() - s.last_sim_activity > silence_limit) {
      lock.unlock();
      spdlog::error("{} heard nothing from the sim for {} s; leaving", who,
                    std::chrono::duration<double>(silence_limit).count());
      return finish(kAgentError, "sim silent");
    }
    // Move on to the newest tick the sim has announced (lockstep: the next one; realtime:
    // possibly skipping ticks we were too slow for).
    if (!s.ticks.empty() && s.ticks.rbegin()->first > k) {
      const std::int64_t next = s.mode == RunMode::kLockstep && k >= 0 && s.ticks.count(k + 1)
                                    ? k + 1
                                    : s.ticks.rbegin()->first;
      k = next;
      s.window.current_tick = k;
      done_round = -1;
      row_sent = false;
      pose_sent = false;
      own_row.reset();
      own_state.reset();
      // Forget what is older than this tick.
      s.ticks.erase(s.ticks.begin(), s.ticks.lower_bound(k));
      s.states.erase(s.states.begin(), s.states.lower_bound(k));
      s.rows.erase(s.rows.begin(), s.rows.lower_bound(k));
      s.poses.erase(s.poses.begin(), s.poses.lower_bound(k));
    }
    const auto tick_it = k >= 0 ? s.ticks.find(k) : s.ticks.end();
    if (tick_it == s.ticks.end()) {
      s.cv.wait_for(lock, std::chrono::milliseconds(100));
      continue;
    }
    const msgs::TickInfo tick = tick_it->second;
    if (tick.finished()) {
      lock.unlock();
      return finish(kAgentDone, "run finished");
    }
    const auto& roster = tick.roster();
    const bool in_roster = std::binary_search(roster.begin(), roster.end(), id);
    s.window.in_swarm = s.window.in_swarm || in_roster;
    if (!in_roster || tick.round() <= done_round) {
      s.cv.wait_for(lock, std::chrono::milliseconds(100));
      continue;
    }
    if (!own_state) {
      const auto st = s.states.find(k);
      if (st == s.states.end()) {
        s.cv.wait_for(lock, std::chrono::milliseconds(100));
        continue;
      }
      own_state = st->second;
    }
    StateVector x;
    x << own_state->rx(), own_state->ry(), own_state->theta(), own_state->v(), own_state->omega(),
        own_state->rz(), own_state->vz();
    const double t = own_state->t();

    if (!row_sent) {
      own_row = core.own_row(t, x);
      msgs::TargetDistances td;
      td.uav_id(id);
      td.run_id(s.run_id);
      td.tick(k);
      td.inside_area(own_row->inside_area);
      td.gamma_x(own_row->gamma.x());
      td.gamma_y(own_row->gamma.y());
      td.gamma_z(own_row->gamma.z());
      td.distances(own_row->distances);
      lock.unlock();
      s.distances_writer->write(&td);
      lock.lock();
      row_sent = true;
      continue;  // re-check the inbox
    }

    // The table: this UAV's row and the tick's row of every other roster member.
    std::vector<DistanceRow> table;
    table.reserve(roster.size());
    bool complete = true;
    for (int member : roster) {
      if (member == id) {
        table.push_back(*own_row);
        continue;
      }
      if (s.mode == RunMode::kLockstep) {
        const auto rit = s.rows.find(k);
        const auto row = rit == s.rows.end() ? decltype(rit->second)::const_iterator{}
                                             : rit->second.find(member);
        if (rit == s.rows.end() || row == rit->second.end()) {
          complete = false;
          break;
        }
        table.push_back(row->second);
      } else if (auto row = s.latest_rows.find(member); row != s.latest_rows.end()) {
        table.push_back(row->second);
      }
    }
    if (!complete) {
      s.cv.wait_for(lock, std::chrono::milliseconds(100));
      continue;
    }
    const std::vector<int> peers = core.pose_peers(table, own_row->gamma);
    // Peers are symmetric: whoever needs this pose is a peer of this UAV, so the pose goes
    // to this UAV's peers, and an agent with no peers publishes none. The writer is
    // addressed ahead of need: to the UAVs that may become peers within kLeadTicks and to
    // recent peers (PoseRecipients), so that a new recipient is matched before it waits.
    if (!pose_sent) {
      pose_sent = true;  // this tick's pose step: addressing, and the pose if anyone needs it
      if (auto changed = addressing.update(k, table, own_row->gamma)) {
        std::vector<std::string> partitions;
        partitions.reserve(changed->size());
        for (int r : *changed) partitions.push_back(pose_partition(r));
        lock.unlock();
        try {
          s.node->set_partitions(*s.pose_writer, partitions);
        } catch (const std::exception& e) {
          spdlog::error("{} cannot address its pose at tick {}: {}", who, k, e.what());
          return finish(kAgentError, "DDS failure");
        }
        lock.lock();
        ++s.stats.pose_recipient_changes;
      }
      if (!peers.empty()) {
        s.stats.poses_needed += peers.size();
        msgs::Pose pose;
        pose.uav_id(id);
        pose.run_id(s.run_id);
        pose.tick(k);
        pose.rx(x[kRx]);
        pose.ry(x[kRy]);
        pose.rz(x[kRz]);
        pose.theta(x[kTheta]);
        pose.v(x[kV]);
        pose.vz(x[kVz]);
        pose.gamma_x(own_row->gamma.x());
        pose.gamma_y(own_row->gamma.y());
        pose.gamma_z(own_row->gamma.z());
        lock.unlock();
        s.pose_writer->write(&pose);
        lock.lock();
        continue;
      }
    }
    std::vector<NeighbourBody> neighbours;
    neighbours.reserve(peers.size());
    for (int p : peers) {
      if (s.mode == RunMode::kLockstep) {
        const auto pit = s.poses.find(k);
        if (pit == s.poses.end() || pit->second.count(p) == 0) {
          complete = false;
          break;
        }
        neighbours.push_back(pit->second.at(p));
      } else if (auto pose = s.latest_poses.find(p); pose != s.latest_poses.end()) {
        neighbours.push_back(pose->second);
      }
    }
    if (!complete) {
      s.cv.wait_for(lock, std::chrono::milliseconds(100));
      continue;
    }

    // Decide and publish Control(k, round).
    std::sort(table.begin(), table.end(),
              [](const DistanceRow& a, const DistanceRow& b) { return a.uav_id < b.uav_id; });
    const std::int32_t round = tick.round();
    lock.unlock();
    TickContext ctx;
    ctx.tick = k;
    ctx.t = t;
    ctx.scenario = &scenario;
    ctx.uav_id = id;
    ctx.state = x;
    ctx.table = table;
    ctx.neighbours = neighbours;
    TickOutput out;
    try {
      out = policy(ctx);
    } catch (const std::exception& e) {
      spdlog::error("{} policy failed at tick {}: {}", who, k, e.what());
      return finish(kAgentError, "policy failed");
    }
    msgs::Control c;
    c.uav_id(id);
    c.run_id(s.run_id);
    c.tick(k);
    c.round(round);
    c.u1(out.u[0]);
    c.u2(out.u[1]);
    c.u3(out.u[2]);
    c.assigned_target(out.assigned_target);
    c.assignment_digest(out.assignment_digest);
    s.control_writer->write(&c);
    s.keeper->note_write(s.control_writer);
    lock.lock();
    done_round = round;
    ++s.stats.ticks;
  }
}

}  // namespace swarm::middleware
