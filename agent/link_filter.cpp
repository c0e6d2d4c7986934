#include "agent/link_filter.hpp"

#include <algorithm>
#include <iterator>

namespace swarm::middleware {

namespace {

// Keeps `q` ordered by arrival tick: the delay is one constant, but realtime offers ticks
// out of order (a late row after a newer one of another sender).
template <class Q, class A>
void insert_by_arrival(Q& q, A a) {
  auto it = std::upper_bound(q.begin(), q.end(), a.arrival,
                             [](std::int64_t t, const auto& e) { return t < e.arrival; });
  q.insert(it, std::move(a));
}

// Offered before: an equal or newer tick of that sender (the table keeps the newest only).
bool seen(std::map<int, std::int64_t>& offered, int sender, std::int64_t j) {
  auto [it, inserted] = offered.try_emplace(sender, j);
  if (inserted) return false;
  if (it->second >= j) return true;
  it->second = j;
  return false;
}

std::int64_t newest(const std::map<int, std::int64_t>& offered, int sender) {
  const auto it = offered.find(sender);
  return it == offered.end() ? -1 : it->second;
}

}  // namespace

LinkFilter::LinkFilter(int self_id, const LinkParams& params, std::int64_t age_limit)
    : self_(self_id), model_(params), age_limit_(age_limit) {}

void LinkFilter::note_own_body(std::int64_t k, const Eigen::Vector3d& p) {
  own_[k] = p;
  while (own_.size() > kOwnHistory) own_.erase(own_.begin());
}

Eigen::Vector3d LinkFilter::own_body_at(std::int64_t j) const {
  if (own_.empty()) return Eigen::Vector3d::Zero();  // never offered before a body is noted
  auto it = own_.upper_bound(j);
  if (it != own_.begin()) --it;
  return it->second;
}

bool LinkFilter::delivered(int sender, std::int64_t j, LinkKind kind,
                           const Eigen::Vector3d& p_sender) const {
  return sender != self_ && model_.delivered(sender, self_, j, kind, p_sender, own_body_at(j));
}

void LinkFilter::offer_row(const DistanceRow& row, std::int64_t j, const Eigen::Vector3d& p_sender) {
  if (seen(offered_rows_, row.uav_id, j)) return;
  if (!delivered(row.uav_id, j, LinkKind::kRow, p_sender)) return;
  insert_by_arrival(pending_rows_, Arrival<DistanceRow>{model_.arrival_tick(j), row.uav_id, j, row});
}

void LinkFilter::offer_pose(const NeighbourBody& body, std::int64_t j) {
  if (seen(offered_poses_, body.id, j)) return;
  if (!delivered(body.id, j, LinkKind::kPose, body.p)) return;
  insert_by_arrival(pending_poses_, Arrival<NeighbourBody>{model_.arrival_tick(j), body.id, j, body});
}

std::int64_t LinkFilter::last_offered_row(int sender) const { return newest(offered_rows_, sender); }
std::int64_t LinkFilter::last_offered_pose(int sender) const { return newest(offered_poses_, sender); }

void LinkFilter::begin_tick(std::int64_t k) {
  while (!pending_rows_.empty() && pending_rows_.front().arrival <= k) {
    auto& a = pending_rows_.front();
    rows_.offer(a.sender, a.sent, std::move(a.sample));
    pending_rows_.pop_front();
  }
  while (!pending_poses_.empty() && pending_poses_.front().arrival <= k) {
    auto& a = pending_poses_.front();
    poses_.offer(a.sender, a.sent, std::move(a.sample));
    pending_poses_.pop_front();
  }
  rows_.expire(k, age_limit_);
  poses_.expire(k, age_limit_);
}

void LinkFilter::table(std::int64_t k, const DistanceRow& own, std::span<const int> roster,
                       std::vector<DistanceRow>& out, TableUse& use) const {
  const auto in_roster = [&](int id) { return std::binary_search(roster.begin(), roster.end(), id); };
  const TableCounts c = merge_table(k, age_limit_, own, rows_, in_roster, out);
  use = TableUse{};
  use.rows = c.rows;
  use.age_sum = c.age_sum;
  use.age_max = c.age_max;
  const auto others = static_cast<std::int64_t>(roster.size()) -
                      (in_roster(own.uav_id) ? 1 : 0);
  use.missing = others - c.active;
  use.complete = use.missing == 0 && c.active == c.rows;
}

void LinkFilter::neighbours(std::int64_t k, std::vector<NeighbourBody>& out) const {
  out.clear();
  for (const auto& e : poses_.entries()) {
    if (usable(k, e.sent_tick, age_limit_)) out.push_back(e.sample);
  }
}

}  // namespace swarm::middleware
