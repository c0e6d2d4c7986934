#pragma once
// Emulated agent-to-agent links (MODEL.md §10) and the age rule (MODEL.md §9): pure,
// seeded, stateless delivery decisions, and the per-receiver table of newest samples.
// The same functions serve the in-process simulator and, at receive time, a distributed
// agent, so the two make the same decisions. Never applied to the sim-to-agent link.

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace swarm {

/// The `links:` scenario section. Checked by the loader: 0 <= loss < 1, delay_ticks >= 0,
/// range_m > 0 (infinity: no range limit), 0 <= seed <= INT_MAX (an integer in YAML).
struct LinkParams {
  double loss = 0.0;              ///< probability that one sample on one directed link is lost
  std::int64_t delay_ticks = 0;   ///< [ticks] a sample sent at tick j arrives at j + delay
  double range_m = std::numeric_limits<double>::infinity();  ///< [m] communication range
  std::uint64_t seed = 0;         ///< loss draws are a pure function of it
};

/// What a sample carries; each kind gets its own loss draw.
enum class LinkKind : std::uint8_t { kRow = 0, kPose = 1, kStatus = 2 };

/// Uniform draw in [0, 1) (53 bits) as a pure function of (seed, sender, receiver, send_tick,
/// kind): splitmix64 folded over the five values. Same on every platform and process.
double link_draw(std::uint64_t seed, int sender, int receiver, std::int64_t send_tick,
                 LinkKind kind);

class LinkModel {
 public:
  explicit LinkModel(const LinkParams& params) : p_(params) {}
  const LinkParams& params() const { return p_; }

  /// The loss draw alone: false iff link_draw(...) < loss.
  bool survives(int sender, int receiver, std::int64_t send_tick, LinkKind kind) const;
  /// The range test: |p_sender - p_receiver| <= range_m, both body positions [m] taken at
  /// the sending tick (3-D distance).
  bool in_range(const Eigen::Vector3d& p_sender, const Eigen::Vector3d& p_receiver) const;
  /// Delivered iff in range and not lost; a delivered sample arrives at arrival_tick().
  bool delivered(int sender, int receiver, std::int64_t send_tick, LinkKind kind,
                 const Eigen::Vector3d& p_sender, const Eigen::Vector3d& p_receiver) const {
    return in_range(p_sender, p_receiver) && survives(sender, receiver, send_tick, kind);
  }
  std::int64_t arrival_tick(std::int64_t send_tick) const { return send_tick + p_.delay_ticks; }

 private:
  LinkParams p_;
};

/// A = round(row_age_limit / dt) ticks (row_age_limit >= 0 [s], dt > 0).
std::int64_t age_limit_ticks(double row_age_limit, double dt);

/// The age rule: at tick k a sample sent at `sent_tick` is usable iff 0 <= k - sent_tick <= A.
inline bool usable(std::int64_t k, std::int64_t sent_tick, std::int64_t age_limit) {
  return sent_tick <= k && k - sent_tick <= age_limit;
}

/// One receiver's table of one sample kind: the newest sample it has from each sender.
/// Entries are kept sorted by increasing sender id.
template <class Sample>
class ReceiverTable {
 public:
  struct Entry {
    int sender = 0;
    std::int64_t sent_tick = 0;
    Sample sample{};
  };

  /// Keeps `sample` if the table holds nothing from `sender` or only an older one
  /// (an equal or newer sent_tick already held wins: duplicates and reordering are harmless).
  void offer(int sender, std::int64_t sent_tick, Sample sample) {
    auto it = std::lower_bound(entries_.begin(), entries_.end(), sender,
                               [](const Entry& e, int id) { return e.sender < id; });
    if (it != entries_.end() && it->sender == sender) {
      if (sent_tick > it->sent_tick) {
        it->sent_tick = sent_tick;
        it->sample = std::move(sample);
      }
      return;
    }
    entries_.insert(it, Entry{sender, sent_tick, std::move(sample)});
  }

  /// Removes every entry the age rule rejects at tick k (sent_tick < k - A).
  void expire(std::int64_t k, std::int64_t age_limit) {
    std::erase_if(entries_, [&](const Entry& e) { return k - e.sent_tick > age_limit; });
  }

  std::span<const Entry> entries() const { return entries_; }
  void clear() { entries_.clear(); }

 private:
  std::vector<Entry> entries_;
};

/// Of the rows of other UAVs in a merged table: how many, their ages [ticks] summed and the
/// largest, and how many of their senders are active at the tick.
struct TableCounts {
  std::int64_t rows = 0;
  std::int64_t age_sum = 0;
  std::int64_t age_max = 0;
  std::int64_t active = 0;
};

/// A receiver's table at tick k (MODEL.md §10.2): its own current row `own` merged in id order
/// with every row of `held` that the age rule admits at k; `active(sender)` says whether a
/// sender is active at k. The one rule of the in-process path (sim/swarm_guidance) and of a
/// receiving agent (agent/link_filter).
template <class Row, class Active>
TableCounts merge_table(std::int64_t k, std::int64_t age_limit, const Row& own,
                        const ReceiverTable<Row>& held, Active&& active, std::vector<Row>& out) {
  out.clear();
  TableCounts c;
  bool own_placed = false;
  for (const auto& e : held.entries()) {
    if (!usable(k, e.sent_tick, age_limit)) continue;
    if (!own_placed && e.sender > own.uav_id) {
      out.push_back(own);
      own_placed = true;
    }
    out.push_back(e.sample);
    const std::int64_t age = k - e.sent_tick;
    ++c.rows;
    c.age_sum += age;
    c.age_max = std::max(c.age_max, age);
    if (active(e.sender)) ++c.active;
  }
  if (!own_placed) out.push_back(own);
  return c;
}

}  // namespace swarm
