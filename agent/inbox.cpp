#include "agent/inbox.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace swarm::middleware {

namespace {

bool all_finite(std::initializer_list<double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

template <class Sample>
void push_bounded(std::vector<Sample>& kept, Sample sample, std::size_t max) {
  if (kept.size() >= max) kept.erase(kept.begin());
  kept.push_back(std::move(sample));
}

}  // namespace

const char* to_string(Reason reason) {
  switch (reason) {
    case Reason::kNone: return "none";
    case Reason::kUnknownId: return "unknown uav id";
    case Reason::kWrongDistanceCount: return "wrong number of distances";
    case Reason::kNonFinite: return "non-finite value";
    case Reason::kNegativeDistance: return "negative distance";
    case Reason::kStaleTick: return "stale tick";
    case Reason::kFutureTick: return "future tick";
    case Reason::kEarlyOverflow: return "future tick (no TickInfo came for it)";
    case Reason::kInvalidTick: return "negative tick";
    case Reason::kNotOwner: return "not from the owner of that uav id";
  }
  return "?";
}

Inbox::Inbox(Config config) : config_(std::move(config)) { window_.lockstep = config_.lockstep; }

Decision Inbox::refuse(const char* topic, int uav, std::int64_t tick, Reason reason) {
  switch (reason) {
    case Reason::kUnknownId: ++stats_.rejected_unknown_id; break;
    case Reason::kWrongDistanceCount:
    case Reason::kNegativeDistance: ++stats_.rejected_malformed; break;
    case Reason::kNonFinite: ++stats_.rejected_nonfinite; break;
    case Reason::kStaleTick: ++stats_.rejected_stale_tick; break;
    case Reason::kFutureTick:
    case Reason::kEarlyOverflow: ++stats_.rejected_future_tick; break;
    case Reason::kNotOwner: ++stats_.rejected_not_owner; break;
    case Reason::kNone:
    case Reason::kInvalidTick: return {Verdict::kRefused, reason};  // not counted
  }
  if (observer_) observer_(Refusal{topic, uav, tick, reason});
  return {Verdict::kRefused, reason};
}

Decision Inbox::check_tick(std::int64_t tick) const {
  switch (window_.classify(tick)) {
    case TickVerdict::kOk: return {Verdict::kAccepted, Reason::kNone};
    case TickVerdict::kEarly: return {Verdict::kKeptEarly, Reason::kNone};
    case TickVerdict::kStale: return {Verdict::kRefused, Reason::kStaleTick};
    case TickVerdict::kFuture: return {Verdict::kRefused, Reason::kFutureTick};
    case TickVerdict::kInvalid: break;
  }
  return {Verdict::kRefused, Reason::kInvalidTick};
}

bool Inbox::owned_by_other(int uav, const SenderKey& from) const {
  const auto it = owners_.find(uav);
  return it != owners_.end() && it->second != from;
}

// Content and sender checks of a row; kAccepted means "store it".
Decision Inbox::check_row(const RowSample& s, const SenderKey& from) {
  const char* topic = "TargetDistances";
  const DistanceRow& r = s.row;
  auto no = [&](Reason why) { return refuse(topic, r.uav_id, s.tick, why); };
  if (config_.known_ids.count(r.uav_id) == 0) return no(Reason::kUnknownId);
  if (r.distances.size() != config_.num_targets) return no(Reason::kWrongDistanceCount);
  bool finite = all_finite({r.gamma.x(), r.gamma.y(), r.gamma.z(), s.body.x(), s.body.y(), s.body.z()});
  bool negative = false;
  for (double d : r.distances) {
    finite = finite && std::isfinite(d);
    negative = negative || d < 0.0;
  }
  if (!finite) return no(Reason::kNonFinite);
  if (negative) return no(Reason::kNegativeDistance);
  const Decision tick = check_tick(s.tick);
  if (tick.verdict == Verdict::kRefused) return no(tick.reason);
  if (tick.verdict == Verdict::kKeptEarly) return tick;
  if (r.uav_id == config_.self_id) return no(Reason::kNotOwner);  // someone speaking for us
  if (owned_by_other(r.uav_id, from)) {
    no(Reason::kNotOwner);
    return {Verdict::kHeldForOwner, Reason::kNotOwner};
  }
  return {Verdict::kAccepted, Reason::kNone};
}

Decision Inbox::check_pose(const PoseSample& s, const SenderKey& from) {
  const char* topic = "Pose";
  const NeighbourBody& b = s.body;
  auto no = [&](Reason why) { return refuse(topic, b.id, s.tick, why); };
  if (config_.known_ids.count(b.id) == 0) return no(Reason::kUnknownId);
  if (b.id == config_.self_id) return no(Reason::kNotOwner);  // someone speaking for us
  if (!all_finite({b.p.x(), b.p.y(), b.p.z(), s.theta, s.v, s.vz, b.gamma.x(), b.gamma.y(),
                   b.gamma.z()})) {
    return no(Reason::kNonFinite);
  }
  // A lockstep Pose writer is TRANSIENT_LOCAL: when this agent becomes one of its recipients
  // (a partition change) it is sent the writer's history, whose older ticks are a replay.
  const auto owner = owners_.find(b.id);
  if (config_.lockstep && window_.current_tick >= 0 && s.tick < window_.current_tick &&
      owner != owners_.end() && owner->second == from) {
    ++stats_.poses_replayed;
    return {Verdict::kReplay, Reason::kNone};
  }
  const Decision tick = check_tick(s.tick);
  if (tick.verdict == Verdict::kRefused) return no(tick.reason);
  if (tick.verdict == Verdict::kKeptEarly) return tick;
  if (owned_by_other(b.id, from)) {
    no(Reason::kNotOwner);
    return {Verdict::kHeldForOwner, Reason::kNotOwner};
  }
  return {Verdict::kAccepted, Reason::kNone};
}

Decision Inbox::offer_row(const RowSample& s, const SenderKey& from) {
  const Decision d = check_row(s, from);
  switch (d.verdict) {
    case Verdict::kAccepted: {
      ++stats_.rows_received;
      const int uav = s.row.uav_id;
      if (config_.lockstep) {
        rows_[s.tick][uav] = s.row;
      } else if (auto it = latest_rows_.find(uav); it == latest_rows_.end() || s.tick >= it->second.first) {
        latest_rows_[uav] = {s.tick, s.row};
      }
      break;
    }
    case Verdict::kKeptEarly:
      if (early_rows_.size() >= kMaxEarly) {
        const RowSample& oldest = early_rows_.front().sample;
        refuse("TargetDistances", oldest.row.uav_id, oldest.tick, Reason::kEarlyOverflow);
      }
      push_bounded(early_rows_, Kept<RowSample>{s, from}, kMaxEarly);
      break;
    case Verdict::kHeldForOwner: push_bounded(held_rows_[from], s, kMaxHeldPerSender); break;
    case Verdict::kReplay:
    case Verdict::kRefused: break;
  }
  return d;
}

Decision Inbox::offer_pose(const PoseSample& s, const SenderKey& from) {
  const Decision d = check_pose(s, from);
  switch (d.verdict) {
    case Verdict::kAccepted: {
      ++stats_.poses_received;
      const int uav = s.body.id;
      if (config_.lockstep) {
        poses_[s.tick][uav] = s.body;
      } else if (auto it = latest_poses_.find(uav); it == latest_poses_.end() || s.tick >= it->second.first) {
        latest_poses_[uav] = {s.tick, s.body};
      }
      break;
    }
    case Verdict::kKeptEarly:
      if (early_poses_.size() >= kMaxEarly) {
        const PoseSample& oldest = early_poses_.front().sample;
        refuse("Pose", oldest.body.id, oldest.tick, Reason::kEarlyOverflow);
      }
      push_bounded(early_poses_, Kept<PoseSample>{s, from}, kMaxEarly);
      break;
    case Verdict::kHeldForOwner: push_bounded(held_poses_[from], s, kMaxHeldPerSender); break;
    case Verdict::kReplay:
    case Verdict::kRefused: break;
  }
  return d;
}

void Inbox::announce(std::int64_t tick) {
  if (tick <= window_.announced_tick) return;
  window_.announced_tick = tick;
  retry_early();
}

// Offers again the kept-early samples that are now in the window (in arrival order).
void Inbox::retry_early() {
  const std::int64_t newest = window_.newest_usable();
  std::vector<Kept<RowSample>> rows = std::move(early_rows_);
  std::vector<Kept<PoseSample>> poses = std::move(early_poses_);
  early_rows_.clear();
  early_poses_.clear();
  for (const auto& k : rows) {
    if (k.sample.tick <= newest) {
      offer_row(k.sample, k.from);
    } else {
      early_rows_.push_back(k);
    }
  }
  for (const auto& k : poses) {
    if (k.sample.tick <= newest) {
      offer_pose(k.sample, k.from);
    } else {
      early_poses_.push_back(k);
    }
  }
}

std::size_t Inbox::owner_ready(int uav, const SenderKey& who) {
  owners_[uav] = who;
  std::size_t taken = 0;
  if (auto it = held_rows_.find(who); it != held_rows_.end()) {
    std::vector<RowSample> held = std::move(it->second);
    held_rows_.erase(it);
    for (const RowSample& r : held) {
      if (r.row.uav_id == uav) {
        taken += offer_row(r, who).verdict == Verdict::kAccepted ? 1 : 0;
      } else {
        push_bounded(held_rows_[who], r, kMaxHeldPerSender);
      }
    }
  }
  if (auto it = held_poses_.find(who); it != held_poses_.end()) {
    std::vector<PoseSample> held = std::move(it->second);
    held_poses_.erase(it);
    for (const PoseSample& p : held) {
      if (p.body.id == uav) {
        taken += offer_pose(p, who).verdict == Verdict::kAccepted ? 1 : 0;
      } else {
        push_bounded(held_poses_[who], p, kMaxHeldPerSender);
      }
    }
  }
  return taken;
}

void Inbox::begin_tick(std::int64_t k) {
  window_.current_tick = k;
  rows_.erase(rows_.begin(), rows_.lower_bound(k));
  poses_.erase(poses_.begin(), poses_.lower_bound(k));
}

const DistanceRow* Inbox::row(std::int64_t k, int uav) const {
  if (!config_.lockstep) {
    const auto it = latest_rows_.find(uav);
    return it == latest_rows_.end() ? nullptr : &it->second.second;
  }
  const auto t = rows_.find(k);
  if (t == rows_.end()) return nullptr;
  const auto it = t->second.find(uav);
  return it == t->second.end() ? nullptr : &it->second;
}

const NeighbourBody* Inbox::pose(std::int64_t k, int uav) const {
  if (!config_.lockstep) {
    const auto it = latest_poses_.find(uav);
    return it == latest_poses_.end() ? nullptr : &it->second.second;
  }
  const auto t = poses_.find(k);
  if (t == poses_.end()) return nullptr;
  const auto it = t->second.find(uav);
  return it == t->second.end() ? nullptr : &it->second;
}

std::int64_t Inbox::newest_row_tick(int uav) const {
  const auto it = latest_rows_.find(uav);
  return config_.lockstep || it == latest_rows_.end() ? -1 : it->second.first;
}

std::int64_t Inbox::newest_pose_tick(int uav) const {
  const auto it = latest_poses_.find(uav);
  return config_.lockstep || it == latest_poses_.end() ? -1 : it->second.first;
}

}  // namespace swarm::middleware
