#pragma once
// The stock agent's Pose addressing, tick by tick, without DDS: to whom this UAV's Pose
// writer is addressed. One home for what swarm-agent does and what the benchmark's bare
// pattern replays (bench/pose_schedule.hpp), so both send the same poses to the same agents.
//
// Before the run the writer is addressed to the pose peers of the scenario's initial states
// (known to every agent, so matching happens during the join). Each tick, once the tick's
// distance table is complete, it is re-addressed (PoseRecipients: grow at once, shrink after a
// hold) to the UAVs that may become pose peers within PoseRecipients::kLeadTicks ticks
// (AgentCore::upcoming_pose_peers, using the previous tick's footprints); when it must grow,
// to those of kGrowthLead leads (each change re-announces the writer to every participant).

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "agent/agent_core.hpp"
#include "agent/pose_recipients.hpp"

namespace swarm::middleware {

class PoseAddressing {
 public:
  /// `core` must outlive this object.
  explicit PoseAddressing(const AgentCore& core);

  /// The recipients to create the Pose writer with: this UAV's pose peers in the table of the
  /// scenario's initial states at t = 0 (ascending; empty without repulsion). Call once,
  /// before the first update().
  std::vector<int> initial_recipients();

  /// Tick `k`'s addressing step with the tick's complete `table` (must hold this UAV's row,
  /// whose footprint is `own_gamma`). Returns the new recipient set (ascending) when the
  /// writer must be re-addressed, std::nullopt when it keeps its current one. Call once per
  /// tick, ticks increasing.
  std::optional<std::vector<int>> update(std::int64_t k, std::span<const DistanceRow> table,
                                         const Eigen::Vector3d& own_gamma);

  /// Current recipients, ascending.
  std::vector<int> recipients() const { return recipients_.recipients(); }
  /// How many times the writer was re-addressed (initial address included if non-empty).
  std::uint64_t changes() const { return recipients_.changes(); }

  /// When the set must grow, it grows to the peers of this many leads (a superset).
  static constexpr std::int64_t kGrowthLead = 3;

 private:
  const AgentCore& core_;
  PoseRecipients recipients_;
  std::map<int, Eigen::Vector3d> previous_gamma_;  // previous tick's footprints, by uav id
};

}  // namespace swarm::middleware
