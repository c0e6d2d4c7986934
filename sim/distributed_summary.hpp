#pragma once
// The "distributed" section of a distributed run's summary.json (docs/outputs.md): what the
// sim measured and counted while running the tick protocol. Pure; never throws (except
// std::bad_alloc).

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "common/link_metrics.hpp"

namespace swarm {

/// The per-tick latency log, bounded: every sample while there are at most kCapacity, then a
/// uniform reservoir of kCapacity of them (Algorithm R, fixed seed: reproducible); the max
/// and the count stay exact. Never throws (except std::bad_alloc, up to kCapacity doubles).
class LatencyLog {
 public:
  static constexpr std::size_t kCapacity = std::size_t{1} << 17;  ///< 1 MiB of samples
  /// A tick's latency [ms].
  void push(double ms);
  const std::vector<double>& samples() const { return samples_; }  ///< any order
  std::uint64_t count() const { return count_; }
  double max() const { return max_; }  ///< 0 when empty

 private:
  std::vector<double> samples_;
  std::uint64_t count_ = 0;
  double max_ = 0.0;
  std::uint64_t rng_ = 0x9e3779b97f4a7c15ULL;  // splitmix64 state
};

/// A vehicle the sim froze because its agent was lost.
struct AgentLoss {
  int uav = 0;
  std::int64_t tick = 0;
  double t = 0.0;         ///< [s] sim time of the tick it was applied at
  double silent_s = 0.0;  ///< [s] since the agent's last Control
};

struct DistributedRunStats {
  std::uint64_t run_id = 0;
  int domain = 0;
  double liveliness_lease_s = 0.0;  ///< [s]
  double heartbeat_period_s = 0.0;  ///< [s]
  int agents = 0;
  double join_s = 0.0;               ///< [s] until every agent was READY
  double wall_s = 0.0;               ///< [s] tick 0 to the last tick
  std::int64_t ticks = 0;            ///< ticks run (num_steps + 1)
  LatencyLog tick_latency_ms;        ///< [ms] per tick (bounded: LatencyLog)
  std::vector<AgentLoss> losses;
  std::uint64_t rounds_repeated = 0;
  std::uint64_t assignment_mismatch_ticks = 0;
  std::vector<std::pair<int, std::uint64_t>> missed_controls;  ///< (uav id, count), id order
  std::uint64_t late_controls = 0;
  /// The tables the applied controls were decided on (MODEL.md §9), and the age limit A.
  TableAges tables;
  std::int64_t age_limit_ticks = 0;
  std::uint64_t lease_flaps = 0;
  struct Rejected {
    std::uint64_t nonfinite = 0, unknown_id = 0, not_owner = 0, future = 0, malformed = 0;
  } rejected_controls;
  /// AgentStatus READY samples refused: an unknown uav id, a seat another participant holds,
  /// a participant that already holds a seat (one seat per participant: docs/trust.md).
  struct RejectedClaims {
    std::uint64_t unknown_id = 0, taken = 0, second_seat = 0;
  } rejected_claims;
};

/// summary.json's "distributed" object: the fields above, tick latency as p50 / p99 (of the
/// log's samples) / max (exact), missed controls as a total, by UAV (non-zero only) and as a
/// fraction of ticks x agents, "tables": {age_limit_ticks, decisions,
/// incomplete_table_decisions, row_age} (TableAges).
nlohmann::json distributed_summary(const DistributedRunStats& stats);

}  // namespace swarm
