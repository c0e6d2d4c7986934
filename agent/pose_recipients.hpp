#pragma once
// Which agents this agent's Pose must reach, tick by tick — pure logic, no DDS.
//
// Poses go only to the agents that need them: agent j needs i's pose at tick k iff i is a pose
// peer of j (may_be_neighbours on the tick-k footprints, a symmetric relation), so i sends
// to exactly its own pose peers. On the wire each recipient is a DDS partition (topics.hpp
// pose_partition): changing the set re-announces the Pose writer to every participant, so
// the set is changed only when it must grow, and a recipient that stopped being a peer is
// dropped only after `hold_ticks` ticks (hysteresis). Deliveries per tick are then
// sum_i |recipients_i| ~ N k instead of N^2 (k = pose peers per agent).
//
// Inputs: the tick and that tick's pose peers (ids). Output: the recipient set to install
// when it has to change (std::nullopt = keep the current one). Recipients are always a
// superset of the tick's peers.

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <vector>

namespace swarm::middleware {

class PoseRecipients {
 public:
  /// Default hold: 50 ticks (0.5 s at dt = 0.01).
  explicit PoseRecipients(std::int64_t hold_ticks = kDefaultHoldTicks);

  /// Peers of tick `tick` (any order, duplicates allowed). Returns the new recipient set
  /// (ascending ids) if it differs from the current one, else std::nullopt. Ticks should
  /// not go backwards; one that does is treated as the newest tick.
  std::optional<std::vector<int>> update(std::int64_t tick, std::span<const int> peers);

  /// Current recipients, ascending.
  std::vector<int> recipients() const;
  /// How many times update() returned a new set.
  std::uint64_t changes() const { return changes_; }

  static constexpr std::int64_t kDefaultHoldTicks = 50;
  /// How far ahead the stock agent addresses its pose (AgentCore::upcoming_pose_peers):
  /// 50 ticks, 0.5 s at dt = 0.01, far longer than a partition change takes to match.
  static constexpr std::int64_t kLeadTicks = 50;

 private:
  std::int64_t hold_ticks_;
  std::map<int, std::int64_t> last_needed_;  // recipient id -> last tick it was a peer
  std::uint64_t changes_ = 0;
};

}  // namespace swarm::middleware
