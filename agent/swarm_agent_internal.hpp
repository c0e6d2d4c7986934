#pragma once
// The private part of SwarmAgent (agent/swarm_agent.hpp): its Impl — the DDS endpoints, what
// the listeners received, the run's constants and the tick being worked on — shared by the
// three files that implement it: swarm_agent.cpp (the listeners and the public class),
// swarm_agent_join.cpp (joining and leaving) and swarm_agent_tick.cpp (the tick loop).
// Not installed (*_internal.hpp, cmake/SwarmInstall.cmake); nothing outside agent/ includes it.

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
#include "agent/duplicate_check.hpp"
#include "agent/inbox.hpp"
#include "agent/link_filter.hpp"
#include "agent/pose_addressing.hpp"
#include "agent/swarm_agent.hpp"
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

namespace detail {

// How long the sim's TickInfo liveliness may stay lost before the agent leaves, in leases
// (1 s at the 0.5 s lease of small swarms).
inline constexpr double kSimGraceLeases = 2.0;
inline constexpr auto kInboxPoll = std::chrono::milliseconds(100);
inline constexpr std::uint64_t kMaxRejectionsLogged = 20;
// Ticks of TickInfo and own UavState kept ahead of the one worked on (the oldest go first).
inline constexpr std::size_t kMaxPendingTicks = TickWindow::kEarlyWindowTicks;
// Realtime: how long into a tick (fraction of dt, from the moment the agent takes it up) it
// waits for its own state of that tick before deciding from its newest older one.
inline constexpr double kStateGraceFraction = 0.3;

inline bool all_finite(const StateVector& x, double t) { return std::isfinite(t) && x.allFinite(); }

inline Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// The logger "agent": every line carries "[agent <id>]" (the same text as the process's
// other lines, which use the default logger's pattern).
inline std::shared_ptr<spdlog::logger> make_logger(int id) {
  auto log = std::make_shared<spdlog::logger>(
      "agent", std::make_shared<spdlog::sinks::stdout_color_sink_mt>());
  log->set_pattern("%H:%M:%S.%e %^%l%$ [agent " + std::to_string(id) + "] %v");
  log->set_level(spdlog::default_logger()->level());
  return log;
}

}  // namespace detail

struct SwarmAgent::Impl {
  Impl(const AgentOptions& o, const std::atomic<bool>& stop_flag)
      : options(o), id(o.uav_id), stop(stop_flag), log(detail::make_logger(o.uav_id)),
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

  // Logs the first detail::kMaxRejectionsLogged rejections (what and from where). Caller holds m.
  void log_rejection(const char* topic, int uav, std::int64_t tick, const char* why) {
    if (rejections_logged >= detail::kMaxRejectionsLogged) return;
    ++rejections_logged;
    log->warn("rejected a {} sample (uav_id {}, tick {}): {}{}", topic, uav, tick, why,
              rejections_logged == detail::kMaxRejectionsLogged ? " (further rejections only counted)"
                                                        : "");
  }
  AgentStats stats_locked() const;
};

}  // namespace swarm::middleware
