#pragma once
// In-process emulation of the agent-to-agent links (MODEL.md §10): every tick each active
// UAV sends its row and its pose; the LinkModel delivers them to every other active UAV
// after the delay, within range and unless lost; each receiver keeps the newest sample per
// sender (ReceiverTable) and uses it under the age rule (MODEL.md §9). Cost O(N^2) per tick.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "allocator/assignment.hpp"
#include "common/links.hpp"
#include "common/repulsion.hpp"
#include "common/scenario.hpp"

namespace swarm {

class LinkedTables {
 public:
  /// Throws std::invalid_argument if the scenario has no `links:` section.
  explicit LinkedTables(const Scenario& scenario);

  /// Tick k (k = 0, 1, ... in order). `positions` and `active` are index-aligned with the
  /// plant's vehicles (body positions [m] of every vehicle at tick k); rows[b] and poses[b]
  /// are what vehicle sender_vehicle[b] (an active one) sends at k. Stores them, delivers the
  /// samples sent at k - delay to the receivers active at k, then expires what the age rule
  /// rejects at k. Throws std::invalid_argument on mismatched sizes.
  void exchange(std::int64_t k, std::span<const Eigen::Vector3d> positions,
                std::span<const char> active, std::span<const DistanceReport> rows,
                std::span<const NeighbourBody> poses, std::span<const std::size_t> sender_vehicle);

  /// What vehicle `vehicle` (plant index) holds of the others, sorted by sender id.
  const ReceiverTable<DistanceReport>& rows(std::size_t vehicle) const { return rows_.at(vehicle); }
  const ReceiverTable<NeighbourBody>& poses(std::size_t vehicle) const { return poses_.at(vehicle); }
  std::int64_t age_limit() const { return age_limit_; }
  /// Plant index of the vehicle with id `id`; throws std::out_of_range if none.
  std::size_t index_of(int id) const;

 private:
  struct Sent {
    std::int64_t k = -1;
    std::vector<Eigen::Vector3d> positions;
    std::vector<DistanceReport> rows;
    std::vector<NeighbourBody> poses;
    std::vector<std::size_t> sender_vehicle;
  };
  void deliver(const Sent& sent, std::span<const char> active);

  LinkModel model_;
  std::int64_t age_limit_;
  std::vector<int> ids_;
  std::vector<Sent> ring_;  // delay + 1 slots; slot k % (delay + 1) holds tick k
  std::vector<ReceiverTable<DistanceReport>> rows_;
  std::vector<ReceiverTable<NeighbourBody>> poses_;
};

}  // namespace swarm
