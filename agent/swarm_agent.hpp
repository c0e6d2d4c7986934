#pragma once
// SwarmAgent: one UAV's membership of a dds-swarm run — the public library for writing an
// agent. It joins the domain, receives the scenario (it needs nothing but its id and the
// domain), takes part in the tick protocol (docs/protocol.md), validates every
// sample it receives, and calls a Policy for the decision of each tick.
//
// A custom agent (another controller or allocator) is a Policy: see
// agent/examples/custom_agent.cpp. The stock policy is AgentCore (the paper's greedy
// assignment and feedback-linearizing controller).
//
//   swarm::middleware::AgentOptions opt;  opt.uav_id = 3;  opt.transport.domain_id = 7;
//   swarm::middleware::SwarmAgent agent(opt, swarm::middleware::stock_policy());
//   return agent.run();   // blocks until the run ends, the sim is lost, or stop()

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "agent/agent_core.hpp"
#include "agent/sim_trust.hpp"
#include "allocator/assignment_digest.hpp"
#include "common/link_metrics.hpp"
#include "common/exit_code.hpp"
#include "middleware/transport_options.hpp"

namespace swarm::middleware {

struct AgentOptions {
  int uav_id = 0;
  TransportOptions transport;
  /// [s] wait this long for a sim's scenario, and (at least) this long for its first tick
  /// (the sim waits up to its own join timeout for every agent before tick 0)
  double join_timeout_s = 30.0;
  /// [s] backstop: no TickInfo/UavState for this long means the sim is gone. (A dead sim is
  /// normally noticed within the TickInfo liveliness lease, 0.5 s; a lockstep tick may
  /// legitimately wait longer, e.g. for a lost peer to be dropped.)
  double sim_timeout_s = 60.0;
  double duplicate_check_s = 1.0;   ///< [s] look for a live agent with the same id first
  /// The run to join (`swarm run` passes the run id it chose: --run-id). Without one the agent
  /// joins — and pins — the first sim it hears (docs/trust.md).
  std::optional<std::uint64_t> expected_run_id;
};

/// What a policy sees at one tick. Everything here crossed DDS (or is the agent's own state).
struct TickContext {
  std::int64_t tick = 0;
  double t = 0.0;  ///< [s] t_k = k dt
  const Scenario* scenario = nullptr;
  int uav_id = 0;
  StateVector state = StateVector::Zero();   ///< this UAV's state of tick k (from the sim)
  std::span<const DistanceRow> table;        ///< the tick's rows of every roster UAV, id order
  std::span<const NeighbourBody> neighbours; ///< poses of this UAV's pose peers, id order
};

struct TickOutput {
  InputVector u = InputVector::Zero();  ///< held over [t_k, t_k+1)
  int assigned_target = kCentroid;      ///< target index this UAV flies to
  std::uint64_t assignment_digest = 0;  ///< assignment_digest() of the whole assignment
  /// The whole assignment of `table` (one entry per UAV in it, by id). Under emulated links
  /// it goes to the sim for summary.json "links" (MODEL.md §10.4); a policy may leave it
  /// empty, and the sim then knows only this UAV's own target.
  Assignment assignment;
};

using Policy = std::function<TickOutput(const TickContext&)>;
/// Builds the policy once the scenario is known. May throw (the agent then exits 1).
using PolicyFactory = std::function<Policy(const Scenario&, int uav_id)>;

/// The stock policy: AgentCore::decide (greedy or optimal per scenario, paper controller).
PolicyFactory stock_policy();

using swarm::assignment_digest;  // allocator/assignment_digest.hpp

/// Counters of what this agent received and rejected.
struct AgentStats {
  std::uint64_t ticks = 0;            ///< controls published
  std::uint64_t rejected_nonfinite = 0;
  std::uint64_t rejected_unknown_id = 0;
  std::uint64_t rejected_stale_tick = 0;
  std::uint64_t rejected_future_tick = 0;
  std::uint64_t rejected_malformed = 0;  ///< e.g. wrong number of distances
  std::uint64_t rejected_not_owner = 0;  ///< from a participant that is not that UAV's agent
  /// The sim's topics: this run's samples from a participant that is not the run's sim
  /// (rejected), and samples of another run (ignored, not rejected: another swarm on the
  /// domain). docs/trust.md.
  SimTopicCounts rejected_not_sim;
  SimTopicCounts other_run;
  std::uint64_t tick_infos_received = 0;  ///< TickInfo samples of this run
  std::uint64_t states_received = 0;     ///< own UavState samples accepted
  std::uint64_t rows_received = 0;       ///< TargetDistances rows of other UAVs accepted
  std::uint64_t poses_received = 0;      ///< Pose samples of other UAVs accepted
  std::uint64_t poses_replayed = 0;      ///< older-tick poses resent on a new match (ignored)
  std::uint64_t poses_needed = 0;         ///< sum over ticks of this agent's pose peers
  std::uint64_t pose_recipient_changes = 0;  ///< partition changes of this agent's Pose writer
  /// Realtime (MODEL.md §9): ticks taken up from the own state (their TickInfo lost or late)
  /// and decisions made from an older own state (the tick's state lost or late).
  std::uint64_t ticks_from_state = 0;
  std::uint64_t stale_states_used = 0;
  TableAges tables;  ///< this agent's decisions: incomplete tables, row ages
  std::uint64_t rejected_total() const {
    return rejected_nonfinite + rejected_unknown_id + rejected_stale_tick + rejected_future_tick +
           rejected_malformed + rejected_not_owner + rejected_not_sim.total();
  }
};

class SwarmAgent {
 public:
  SwarmAgent(AgentOptions options, PolicyFactory policy_factory);
  ~SwarmAgent();
  SwarmAgent(const SwarmAgent&) = delete;
  SwarmAgent& operator=(const SwarmAgent&) = delete;

  /// Joins and flies until the run ends. Returns a swarm::ExitCode: kExitOk (the run
  /// finished), kExitFailure (sim lost or silent, no or unusable scenario, DDS or policy
  /// failure), kExitDuplicateId (another live agent flies this id), kExitInterrupted (stop()).
  /// Logs with spdlog (a logger "agent" whose lines carry "[agent <id>]").
  int run();
  /// Asks run() to leave cleanly; async-signal-safe (sets an atomic flag).
  void stop() { stop_.store(true); }
  AgentStats stats() const;

 private:
  struct Impl;  // DDS endpoints, inbox and tick state (agent/swarm_agent_internal.hpp)
  AgentOptions options_;
  PolicyFactory factory_;
  std::atomic<bool> stop_{false};
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::middleware
