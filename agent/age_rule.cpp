#include "agent/age_rule.hpp"

#include <algorithm>

namespace swarm::middleware {

const DistanceRow* AgeRule::row(const Inbox& inbox, std::int64_t k, int member,
                                TableUse& use) const {
  const DistanceRow* row = inbox.row(k, member);
  if (row == nullptr) return nullptr;
  const std::int64_t age =
      lockstep_ ? 0 : std::max<std::int64_t>(0, k - inbox.newest_row_tick(member));
  if (age > age_limit_) return nullptr;
  ++use.rows;
  use.age_sum += age;
  use.age_max = std::max(use.age_max, age);
  return row;
}

const NeighbourBody* AgeRule::pose(const Inbox& inbox, std::int64_t k, int peer) const {
  const NeighbourBody* body = inbox.pose(k, peer);
  if (lockstep_) return body;
  std::int64_t sent = body ? inbox.newest_pose_tick(peer) : -1;
  if (const auto it = row_bodies_.find(peer); it != row_bodies_.end() && it->second.first > sent) {
    body = &it->second.second;
    sent = it->second.first;
  }
  if (body == nullptr) return nullptr;
  return std::max<std::int64_t>(0, k - sent) > age_limit_ ? nullptr : body;
}

void AgeRule::note_row(const RowSample& row) {
  if (lockstep_) return;  // lockstep uses the tick's pose only
  auto [it, inserted] = row_bodies_.try_emplace(row.row.uav_id, row.tick, NeighbourBody{});
  if (!inserted && it->second.first >= row.tick) return;
  it->second = {row.tick, NeighbourBody{row.row.uav_id, row.body, row.row.gamma}};
}

}  // namespace swarm::middleware
