#pragma once
// Inbox: what an agent does with each distance row and pose that reaches it — pure logic, no
// DDS, not thread-safe (the caller serialises calls).
//
// offer_row / offer_pose return an explicit Verdict:
//   kAccepted      stored; the tick's table (lockstep) or the newest per UAV (realtime);
//   kKeptEarly     ahead of the newest announced tick (TickWindow kEarly): kept and offered
//                  again by announce() once the sim announces its tick (topics are not
//                  ordered: a row can overtake the TickInfo of its tick);
//   kHeldForOwner  not from the UAV's owner as the sim's RunStatus names it (set_owners):
//                  kept (a few per sender, from a bounded number of senders) and offered
//                  again should the sender become the owner (a restarted agent's first row
//                  can overtake the RunStatus naming it). Counted as not_owner at once when
//                  another participant owns the UAV; when no owner is known yet (the
//                  RunStatus not here yet) only if it is dropped unclaimed;
//   kReplay        a lockstep pose of an older tick from its owner (a TRANSIENT_LOCAL
//                  history resent on a new match): ignored, counted, not an error;
//   kRefused       never used; `reason` says why (counted in stats()).
// Checks, in order — rows: id known, distance count, finite, non-negative, tick window, not
// this agent's own id, owner; poses: id known, not own id, finite, replay, tick window,
// owner. Content first, then who sent it: every bad sample is counted as what it is.
// Each counted refusal (also the oldest kept-early sample dropped at kMaxEarly) is reported
// to the refusal observer, if set. Never throws (except std::bad_alloc).

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <vector>

#include "agent/agent_core.hpp"  // DistanceRow
#include "agent/tick_window.hpp"
#include "common/repulsion.hpp"  // NeighbourBody

namespace swarm::middleware {

/// A DDS participant's identity (its 12-byte GUID prefix), as the inbox compares senders.
using SenderKey = std::array<std::uint8_t, 12>;

/// A TargetDistances sample in model terms.
struct RowSample {
  std::int64_t tick = 0;
  DistanceRow row;  ///< row.uav_id: the sender's UAV
  Eigen::Vector3d body = Eigen::Vector3d::Zero();  ///< [m] sender's body position at `tick`
};

/// A Pose sample in model terms (theta, v, vz cross the wire and are checked, not used).
struct PoseSample {
  std::int64_t tick = 0;
  NeighbourBody body;  ///< body.id: the sender's UAV
  double theta = 0.0, v = 0.0, vz = 0.0;
};

enum class Verdict { kAccepted, kKeptEarly, kHeldForOwner, kReplay, kRefused };

enum class Reason {
  kNone,
  kUnknownId,
  kWrongDistanceCount,
  kNonFinite,
  kNegativeDistance,
  kStaleTick,
  kFutureTick,
  kEarlyOverflow,  ///< kept early, dropped as the oldest of kMaxEarly (counted as future)
  kInvalidTick,    ///< negative tick: refused, not counted (never written by a sane peer)
  kNotOwner,
};
/// The log text of a reason ("stale tick", "not from the owner of that uav id", ...).
const char* to_string(Reason reason);

struct Decision {
  Verdict verdict = Verdict::kRefused;
  Reason reason = Reason::kNone;  ///< kNone unless kRefused / kHeldForOwner (kNotOwner)
};

/// A counted refusal, for the log.
struct Refusal {
  const char* topic;  ///< "TargetDistances" or "Pose"
  int uav_id;
  std::int64_t tick;
  Reason reason;
};

struct InboxStats {
  std::uint64_t rejected_nonfinite = 0;
  std::uint64_t rejected_unknown_id = 0;
  std::uint64_t rejected_stale_tick = 0;
  std::uint64_t rejected_future_tick = 0;
  std::uint64_t rejected_malformed = 0;  ///< wrong number of distances, negative distance
  std::uint64_t rejected_not_owner = 0;
  std::uint64_t rows_received = 0;   ///< rows accepted
  std::uint64_t poses_received = 0;  ///< poses accepted
  std::uint64_t poses_replayed = 0;
};

class Inbox {
 public:
  struct Config {
    int self_id = 0;              ///< this agent's UAV id
    std::set<int> known_ids;      ///< the scenario's UAV ids
    std::size_t num_targets = 0;  ///< distances per row
    bool lockstep = true;
  };
  static constexpr std::size_t kMaxEarly = 512;         ///< per kind; the oldest is dropped
  static constexpr std::size_t kMaxHeldPerSender = 8;   ///< per kind; the oldest is dropped
  static constexpr std::size_t kMaxHeldSenders = 64;    ///< per kind; more: refused at once

  explicit Inbox(Config config);

  Decision offer_row(const RowSample& sample, const SenderKey& from);
  Decision offer_pose(const PoseSample& sample, const SenderKey& from);

  /// The sim announced tick `tick` (a TickInfo not marking the end). If newer than the newest
  /// announced one, kept-early samples now in the window are offered again.
  void announce(std::int64_t tick);
  /// `who` owns `uav` from now on, and what it sent for `uav` before (held) is offered
  /// again. Returns how many were accepted.
  std::size_t set_owner(int uav, const SenderKey& who);
  /// The sim's owner table (RunStatus): exactly these UAVs have an owner from now on; held
  /// samples of new owners are offered again. Returns how many were accepted.
  std::size_t set_owners(const std::map<int, SenderKey>& owners);
  /// The agent works on tick k now: rows and poses of older ticks are forgotten.
  void begin_tick(std::int64_t k);
  /// The agent is in tick k's roster (TickWindow::in_swarm from then on).
  void joined_roster() { window_.in_swarm = true; }

  /// Lockstep: the row of `uav` for tick k; realtime: its newest row (k ignored). nullptr: none.
  const DistanceRow* row(std::int64_t k, int uav) const;
  /// As row(), with the tick it was sent at and its sender's body (emulated links).
  const RowSample* row_sample(std::int64_t k, int uav) const;
  /// As row(), for a pose.
  const NeighbourBody* pose(std::int64_t k, int uav) const;
  /// Realtime: the tick of `uav`'s newest row / pose (the one row() / pose() return); -1 when
  /// there is none, and always in lockstep. For the age rule (MODEL.md §9).
  std::int64_t newest_row_tick(int uav) const;
  std::int64_t newest_pose_tick(int uav) const;

  const InboxStats& stats() const { return stats_; }
  const TickWindow& window() const { return window_; }
  void set_refusal_observer(std::function<void(const Refusal&)> observer) {
    observer_ = std::move(observer);
  }

 private:
  template <class Sample>
  struct Kept {
    Sample sample;
    SenderKey from;
  };
  template <class Sample>
  struct Held {
    Sample sample;
    bool counted;  // counted as not_owner when held (another participant owned the UAV)
  };
  template <class Sample>
  using HeldMap = std::map<SenderKey, std::vector<Held<Sample>>>;

  Decision check_row(const RowSample& s, const SenderKey& from);
  Decision check_pose(const PoseSample& s, const SenderKey& from);
  Decision check_tick(std::int64_t tick) const;
  Decision check_owner(const char* topic, int uav, std::int64_t tick, const SenderKey& from);
  template <class Sample>
  void hold(HeldMap<Sample>& held, const char* topic, const Sample& s, const SenderKey& from,
            bool counted);
  template <class Sample>
  std::size_t retry_held(HeldMap<Sample>& held, int uav, const SenderKey& who);
  Decision refuse(const char* topic, int uav, std::int64_t tick, Reason reason);
  void retry_early();

  Config config_;
  TickWindow window_;
  InboxStats stats_;
  std::map<int, SenderKey> owners_;  // uav id -> its agent's participant (the sim's RunStatus)
  std::map<std::int64_t, std::map<int, RowSample>> rows_;       // lockstep
  std::map<std::int64_t, std::map<int, NeighbourBody>> poses_;  // lockstep
  std::map<int, RowSample> latest_rows_;                                // realtime
  std::map<int, std::pair<std::int64_t, NeighbourBody>> latest_poses_;  // realtime
  std::vector<Kept<RowSample>> early_rows_;
  std::vector<Kept<PoseSample>> early_poses_;
  HeldMap<RowSample> held_rows_;
  HeldMap<PoseSample> held_poses_;
  std::function<void(const Refusal&)> observer_;
};

}  // namespace swarm::middleware
