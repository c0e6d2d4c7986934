#pragma once
// The Pose traffic of a scenario's lockstep run, precomputed: for every tick and UAV, whose
// poses that UAV's agent waits for (pose peers) and when its Pose writer is re-addressed
// (recipients). bare_pattern replays it (`--scenario`) so that its baseline moves the same
// poses to the same agents as `swarm run` of that scenario, with no maths in the timed loop.
//
// Computed from the in-process run (Plant + SwarmGuidance, which a lockstep swarm reproduces
// to the bit): each tick's table is every active vehicle's AgentCore::own_row, the peers are
// AgentCore::pose_peers and the addressing is PoseAddressing — the stock agent's own calls.
//
// Text form (read_pose_schedule gives errors as "<where>:<line>: ..."):
//   dds-swarm pose schedule 1
//   uavs N ticks T targets M
//   <k> <id> <peers> <recipients>      one line per tick k = -1 .. T-1 and UAV id = 1 .. N
// k = -1 is the address before the run; <peers> and <recipients> are comma-separated ids
// ascending or "-" (none); <recipients> is "=" when the writer keeps its current address.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "common/scenario.hpp"

namespace swarm::bench {

struct PoseStep {
  std::vector<int> peers;                     ///< whose poses the agent waits for (ascending)
  std::optional<std::vector<int>> readdress;  ///< new recipients of its Pose writer, if changed
};

struct PoseSchedule {
  int num_uavs = 0;            ///< UAV ids 1 .. num_uavs
  std::int64_t num_ticks = 0;  ///< ticks 0 .. num_ticks - 1 (a run's num_steps + 1)
  int num_targets = 0;         ///< distances per TargetDistances row
  std::vector<std::vector<int>> initial;      ///< [id - 1]: recipients before the run
  std::vector<std::vector<PoseStep>> steps;   ///< [id - 1][k]

  /// Poses delivered in the run: per tick, the recipients of each agent that writes one
  /// (an agent with no peers writes none).
  std::uint64_t pose_deliveries() const;
  /// Mean number of pose peers per agent and tick.
  double mean_pose_peers() const;
  /// Agents whose initial recipients include `id` (the Pose writers its reader matches at join).
  int initial_writers_to(int id) const;
};

/// The schedule of `scenario`'s lockstep run. Throws std::invalid_argument if its UAV ids are
/// not 1 .. N (the bare pattern's ids), std::runtime_error if the run cannot be computed.
PoseSchedule pose_schedule_of(const Scenario& scenario);

void write_pose_schedule(const PoseSchedule& schedule, std::ostream& out);
/// Throws std::runtime_error naming `where` and the line on malformed text.
PoseSchedule read_pose_schedule(std::istream& in, const std::string& where);

}  // namespace swarm::bench
