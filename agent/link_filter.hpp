#pragma once
// LinkFilter: the emulated links of MODEL.md §10 at one receiving agent — pure logic, no DDS,
// not thread-safe (the caller serialises calls).
//
// The wire itself brings every row and pose; the filter decides what of it this UAV hears.
// Each sample is offered once with the tick j it was sent at and its sender's body position
// at j; the LinkModel (common/links.hpp, the stateless draw the in-process path uses) decides
// from that body, this UAV's own body at j and (sender, receiver, j, kind) whether it is
// delivered; a delivered sample arrives at j + delay and then enters the receiver's table of
// newest samples (ReceiverTable); a decision at tick k uses what the age rule admits at k.
// Offered tick by tick in lockstep (every roster member's row and every pose peer's pose of
// the tick), the tables equal those of the in-process path (sim/linked_tables). Never throws
// (except std::bad_alloc).

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <map>
#include <span>
#include <vector>

#include "agent/age_rule.hpp"  // TableUse
#include "agent/agent_core.hpp"  // DistanceRow
#include "common/links.hpp"
#include "common/repulsion.hpp"  // NeighbourBody

namespace swarm::middleware {

class LinkFilter {
 public:
  /// `age_limit` [ticks] = A (MODEL.md §9), >= 0.
  LinkFilter(int self_id, const LinkParams& params, std::int64_t age_limit);

  /// This UAV's body position [m] at tick k (noted before the samples of k are offered; a
  /// sample of a tick without a noted body is judged with the nearest earlier one, else the
  /// earliest kept: realtime, its own state lost). The last kOwnHistory ticks are kept.
  void note_own_body(std::int64_t k, const Eigen::Vector3d& p);
  /// A row of `row.uav_id` sent at tick j, its sender's body at j. Offering a sample of a
  /// sender and tick again changes nothing.
  void offer_row(const DistanceRow& row, std::int64_t j, const Eigen::Vector3d& p_sender);
  /// A pose (body.p: the sender's body at j) sent at tick j.
  void offer_pose(const NeighbourBody& body, std::int64_t j);
  /// The newest tick offered of `sender`'s rows / poses, -1 if none.
  std::int64_t last_offered_row(int sender) const;
  std::int64_t last_offered_pose(int sender) const;

  /// Tick k: what arrives by k enters the tables; what the age rule rejects at k leaves.
  void begin_tick(std::int64_t k);

  /// The table of tick k: `own` merged in id order with every usable row. `roster`: the UAVs
  /// active at k (increasing); the table is complete iff it holds exactly them. `use` gets
  /// the rows of others, their ages and the roster members missing.
  void table(std::int64_t k, const DistanceRow& own, std::span<const int> roster,
             std::vector<DistanceRow>& out, TableUse& use) const;
  /// The usable poses at tick k, by increasing sender id.
  void neighbours(std::int64_t k, std::vector<NeighbourBody>& out) const;

  static constexpr std::size_t kOwnHistory = 4096;  ///< [ticks] own bodies kept

 private:
  template <class Sample>
  struct Arrival {
    std::int64_t arrival = 0;
    int sender = 0;
    std::int64_t sent = 0;
    Sample sample;
  };
  Eigen::Vector3d own_body_at(std::int64_t j) const;
  bool delivered(int sender, std::int64_t j, LinkKind kind, const Eigen::Vector3d& p_sender) const;

  int self_;
  LinkModel model_;
  std::int64_t age_limit_;
  std::map<std::int64_t, Eigen::Vector3d> own_;  // tick -> own body
  std::map<int, std::int64_t> offered_rows_, offered_poses_;
  std::deque<Arrival<DistanceRow>> pending_rows_;    // in order of arrival tick
  std::deque<Arrival<NeighbourBody>> pending_poses_;
  ReceiverTable<DistanceRow> rows_;
  ReceiverTable<NeighbourBody> poses_;
};

}  // namespace swarm::middleware
