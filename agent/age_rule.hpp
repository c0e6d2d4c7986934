#pragma once
// AgeRule: what an agent uses at tick k of the rows and poses it holds of the other UAVs
// (MODEL.md §9) — pure logic, no DDS, not thread-safe (the caller serialises calls).
//
// Lockstep: the tick's row and pose as the inbox holds them, age 0. Realtime: a UAV's newest
// row, if its age k − j is at most the limit A (a row already a tick ahead has age 0); for a
// pose, the newer of the peer's newest pose and the body its newest row carried (rows reach
// every agent, poses only the peers their sender addressed), under the same limit. Beyond A
// the UAV is out of the table / the repulsion sum. Never throws (except std::bad_alloc).

#include <cstdint>
#include <map>
#include <utility>

#include "agent/inbox.hpp"

namespace swarm::middleware {

/// What one decision's table held of the other UAVs: complete iff a usable row of every
/// roster member; rows of others used, the sum and the largest of their ages.
struct TableUse {
  bool complete = true;
  std::int64_t missing = 0;  ///< roster members out of the table
  std::int64_t rows = 0;
  std::int64_t age_sum = 0;  ///< [ticks]
  std::int64_t age_max = 0;  ///< [ticks]
};

class AgeRule {
 public:
  /// `age_limit` [ticks] = A (age_limit_ticks of params.row_age_limit), >= 0.
  AgeRule(bool lockstep, std::int64_t age_limit) : lockstep_(lockstep), age_limit_(age_limit) {}

  /// `member`'s row usable at tick k, or nullptr; a usable row is counted in `use`.
  const DistanceRow* row(const Inbox& inbox, std::int64_t k, int member, TableUse& use) const;
  /// `peer`'s body usable at tick k, or nullptr.
  const NeighbourBody* pose(const Inbox& inbox, std::int64_t k, int peer) const;
  /// Keeps the body of an accepted row if it is its sender's newest (realtime; lockstep:
  /// nothing to keep).
  void note_row(const RowSample& row);

 private:
  bool lockstep_;
  std::int64_t age_limit_;
  std::map<int, std::pair<std::int64_t, NeighbourBody>> row_bodies_;  // by UAV: tick, body
};

}  // namespace swarm::middleware
