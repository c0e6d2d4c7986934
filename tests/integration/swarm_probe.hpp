#pragma once
// SwarmProbe: a test's own DDS participant on a swarm's domain (loopback only). It watches
// the run — ScenarioInfo, TickInfo, RunStatus, AgentStatus and the liveliness of every
// agent's Control writer — so that a test waits on what it observes (a tick reached, a lease
// expired) instead of sleeping; and it can stand in for the agent of one UAV (act_as_agent).
//
// Create it after the sim and BEFORE the agents, then wait_for_scenario(): a reader that
// matches a lockstep sim mid-run may get no TickInfo until the sim pauses (docs/protocol.md
// "Late joiners"), so a probe created late sees no ticks. Every wait is bounded; every method is
// thread-safe. The probe must outlive nothing it was given; destroying it deletes its
// participant (its agent, if any, then vanishes from the run like a killed process).

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "middleware/dds_node.hpp"
#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"

namespace swarm::testing {

class SwarmProbe {
 public:
  using Clock = std::chrono::steady_clock;

  /// Joins `domain` with readers sized for a run of `num_uavs` UAVs in `mode` (both must be
  /// the run's: the Control reader's lease is liveliness_lease_for(num_uavs)). Throws on
  /// DDS failure.
  SwarmProbe(int domain, int num_uavs,
             swarm::middleware::RunMode mode = swarm::middleware::RunMode::kLockstep);
  ~SwarmProbe();
  SwarmProbe(const SwarmProbe&) = delete;
  SwarmProbe& operator=(const SwarmProbe&) = delete;

  /// Waits until the sim's ScenarioInfo arrived; its run id (0 if none within `timeout`).
  std::uint64_t wait_for_scenario(std::chrono::milliseconds timeout);
  /// Waits until a TickInfo with tick >= k arrived; false after `timeout`.
  bool wait_for_tick(std::int64_t k, std::chrono::milliseconds timeout);
  /// Newest tick seen (-1 before the first TickInfo).
  std::int64_t max_tick();
  /// When the first TickInfo of tick k arrived, if it did.
  std::optional<Clock::time_point> tick_arrival(std::int64_t k);
  /// Waits for the Control writer of UAV `uav`'s agent (known from its AgentStatus) to lose
  /// its liveliness lease after `since`; the time the probe noticed it, or nullopt.
  std::optional<Clock::time_point> wait_for_lease_expiry(int uav, Clock::time_point since,
                                                         std::chrono::milliseconds timeout);

  /// Rule of act_as_agent: whether to answer tick k (round r) with a Control, and with what.
  struct Answer {
    bool send = false;
    std::array<double, 3> u{0.0, 0.0, 0.0};
  };
  using AnswerRule = std::function<Answer(std::int64_t tick)>;
  /// From now on the probe is the agent of UAV `uav` for the sim: it announces AGENT_READY
  /// once the ScenarioInfo is here, keeps its Control and AgentStatus writers alive
  /// (assert_liveliness every 0.1 s, whether or not it answers), and answers every TickInfo
  /// whose roster holds `uav` as `rule` says (Control with assigned_target -1, digest 0).
  /// It publishes no rows or poses: for swarms of one UAV. Call once.
  void act_as_agent(int uav, AnswerRule rule);
  /// Controls written by act_as_agent so far.
  std::uint64_t controls_sent();

 private:
  void on_tick(const swarm::msgs::TickInfo& t);
  void on_control_liveliness(const eprosima::fastdds::dds::LivelinessChangedStatus& st);
  void announce_ready();  // caller does not hold m_

  int num_uavs_;
  swarm::middleware::RunMode mode_;
  std::mutex m_;
  std::condition_variable cv_;
  std::uint64_t run_id_ = 0;
  std::int64_t max_tick_ = -1;
  std::map<std::int64_t, Clock::time_point> tick_arrivals_;
  // Owners of UAV ids (AgentStatus READY) and lease expiries of Control writers, by participant.
  std::map<int, eprosima::fastrtps::rtps::GuidPrefix_t> owners_;
  std::vector<std::pair<eprosima::fastrtps::rtps::GuidPrefix_t, Clock::time_point>> expiries_;

  // Stand-in agent (act_as_agent).
  int agent_uav_ = 0;
  AnswerRule rule_;
  bool ready_sent_ = false;
  std::uint64_t controls_sent_ = 0;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* control_writer_ = nullptr;
  std::thread keeper_;
  bool stopping_ = false;

  // Listeners outlive the node (declared first, destroyed last).
  swarm::middleware::SampleListener<swarm::msgs::ScenarioInfo> scenario_listener_;
  swarm::middleware::SampleListener<swarm::msgs::TickInfo> tick_listener_;
  swarm::middleware::SampleListener<swarm::msgs::AgentStatus> status_listener_;
  swarm::middleware::SampleListener<swarm::msgs::Control> control_listener_;
  std::unique_ptr<swarm::middleware::DdsNode> node_;
};

}  // namespace swarm::testing
