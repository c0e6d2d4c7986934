#include "sim/linked_tables.hpp"

#include <algorithm>
#include <stdexcept>

namespace swarm {
namespace {

const LinkParams& require_links(const Scenario& scenario) {
  if (!scenario.links) throw std::invalid_argument("LinkedTables: the scenario has no links:");
  return *scenario.links;
}

}  // namespace

LinkedTables::LinkedTables(const Scenario& scenario)
    : model_(require_links(scenario)),
      age_limit_(age_limit_ticks(scenario.params.row_age_limit, scenario.params.dt)),
      ring_(static_cast<std::size_t>(model_.params().delay_ticks) + 1),
      rows_(scenario.uavs.size()),
      poses_(scenario.uavs.size()) {
  ids_.reserve(scenario.uavs.size());
  for (const UavSpec& u : scenario.uavs) ids_.push_back(u.id);
}

std::size_t LinkedTables::index_of(int id) const {
  const auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
  if (it == ids_.end() || *it != id) throw std::out_of_range("LinkedTables: unknown UAV id");
  return static_cast<std::size_t>(it - ids_.begin());
}

void LinkedTables::exchange(std::int64_t k, std::span<const Eigen::Vector3d> positions,
                            std::span<const char> active, std::span<const DistanceReport> rows,
                            std::span<const NeighbourBody> poses,
                            std::span<const std::size_t> sender_vehicle) {
  if (positions.size() != ids_.size() || active.size() != ids_.size() ||
      rows.size() != poses.size() || rows.size() != sender_vehicle.size()) {
    throw std::invalid_argument("LinkedTables::exchange: mismatched sizes");
  }
  const std::int64_t slots = static_cast<std::int64_t>(ring_.size());
  Sent& now = ring_[static_cast<std::size_t>(k % slots)];
  now.k = k;
  now.positions.assign(positions.begin(), positions.end());
  now.rows.assign(rows.begin(), rows.end());
  now.poses.assign(poses.begin(), poses.end());
  now.sender_vehicle.assign(sender_vehicle.begin(), sender_vehicle.end());

  const std::int64_t j = k - model_.params().delay_ticks;
  if (j >= 0) {
    const Sent& sent = ring_[static_cast<std::size_t>(j % slots)];
    if (sent.k == j) deliver(sent, active);
  }
  for (std::size_t r = 0; r < ids_.size(); ++r) {
    rows_[r].expire(k, age_limit_);
    poses_[r].expire(k, age_limit_);
  }
}

void LinkedTables::deliver(const Sent& sent, std::span<const char> active) {
  for (std::size_t r = 0; r < ids_.size(); ++r) {
    if (!active[r]) continue;
    const int receiver = ids_[r];
    for (std::size_t b = 0; b < sent.sender_vehicle.size(); ++b) {
      const std::size_t s = sent.sender_vehicle[b];
      if (s == r) continue;
      const int sender = ids_[s];
      if (!model_.in_range(sent.positions[s], sent.positions[r])) continue;
      if (model_.survives(sender, receiver, sent.k, LinkKind::kRow)) {
        rows_[r].offer(sender, sent.k, sent.rows[b]);
      }
      if (model_.survives(sender, receiver, sent.k, LinkKind::kPose)) {
        poses_[r].offer(sender, sent.k, sent.poses[b]);
      }
    }
  }
}

}  // namespace swarm
