#include "agent/inbox.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <type_traits>
#include <utility>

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

int uav_of(const RowSample& s) { return s.row.uav_id; }
int uav_of(const PoseSample& s) { return s.body.id; }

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

// From the owner: accept. Else hold it (for a sender that may yet become the owner),
// counted as not_owner now if another participant owns the UAV.
Decision Inbox::check_owner(const char* topic, int uav, std::int64_t tick, const SenderKey& from) {
  const auto it = owners_.find(uav);
  if (it != owners_.end() && it->second == from) return {Verdict::kAccepted, Reason::kNone};
  if (it != owners_.end()) refuse(topic, uav, tick, Reason::kNotOwner);
  return {Verdict::kHeldForOwner, Reason::kNotOwner};
}

// Keeps a sample for its sender (bounded: per sender, and in senders); a sample dropped that
// was not counted when held is counted now.
template <class Sample>
void Inbox::hold(HeldMap<Sample>& held, const char* topic, const Sample& s, const SenderKey& from,
                 bool counted) {
  auto it = held.find(from);
  if (it == held.end()) {
    if (held.size() >= kMaxHeldSenders) {
      if (!counted) refuse(topic, uav_of(s), s.tick, Reason::kNotOwner);
      return;
    }
    it = held.emplace(from, std::vector<Held<Sample>>{}).first;
  }
  std::vector<Held<Sample>>& kept = it->second;
  if (kept.size() >= kMaxHeldPerSender) {
    const Held<Sample>& oldest = kept.front();
    if (!oldest.counted) refuse(topic, uav_of(oldest.sample), oldest.sample.tick, Reason::kNotOwner);
    kept.erase(kept.begin());
  }
  kept.push_back(Held<Sample>{s, counted});
}

// Offers again what `who` sent for `uav` (it owns it now); returns how many were accepted.
template <class Sample>
std::size_t Inbox::retry_held(HeldMap<Sample>& held, int uav, const SenderKey& who) {
  const auto it = held.find(who);
  if (it == held.end()) return 0;
  std::vector<Held<Sample>> kept = std::move(it->second);
  held.erase(it);
  std::size_t taken = 0;
  for (const Held<Sample>& h : kept) {
    if (uav_of(h.sample) != uav) {
      held[who].push_back(h);
    } else if constexpr (std::is_same_v<Sample, RowSample>) {
      taken += offer_row(h.sample, who).verdict == Verdict::kAccepted ? 1 : 0;
    } else {
      taken += offer_pose(h.sample, who).verdict == Verdict::kAccepted ? 1 : 0;
    }
  }
  return taken;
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
  return check_owner(topic, r.uav_id, s.tick, from);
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
  return check_owner(topic, b.id, s.tick, from);
}

Decision Inbox::offer_row(const RowSample& s, const SenderKey& from) {
  const bool owned = owners_.count(s.row.uav_id) != 0;  // before: check_row does not change it
  const Decision d = check_row(s, from);
  switch (d.verdict) {
    case Verdict::kAccepted: {
      ++stats_.rows_received;
      const int uav = s.row.uav_id;
      if (config_.lockstep) {
        rows_[s.tick][uav] = s;
      } else if (auto it = latest_rows_.find(uav); it == latest_rows_.end() || s.tick >= it->second.tick) {
        latest_rows_[uav] = s;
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
    case Verdict::kHeldForOwner: hold(held_rows_, "TargetDistances", s, from, owned); break;
    case Verdict::kReplay:
    case Verdict::kRefused: break;
  }
  return d;
}

Decision Inbox::offer_pose(const PoseSample& s, const SenderKey& from) {
  const bool owned = owners_.count(s.body.id) != 0;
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
    case Verdict::kHeldForOwner: hold(held_poses_, "Pose", s, from, owned); break;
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

std::size_t Inbox::set_owner(int uav, const SenderKey& who) {
  owners_[uav] = who;
  return retry_held(held_rows_, uav, who) + retry_held(held_poses_, uav, who);
}

std::size_t Inbox::set_owners(const std::map<int, SenderKey>& owners) {
  const std::map<int, SenderKey> old = std::exchange(owners_, owners);
  std::size_t taken = 0;
  for (const auto& [uav, who] : owners_) {
    const auto it = old.find(uav);
    if (it != old.end() && it->second == who) continue;
    taken += retry_held(held_rows_, uav, who) + retry_held(held_poses_, uav, who);
  }
  return taken;
}

void Inbox::begin_tick(std::int64_t k) {
  window_.current_tick = k;
  rows_.erase(rows_.begin(), rows_.lower_bound(k));
  poses_.erase(poses_.begin(), poses_.lower_bound(k));
}

const RowSample* Inbox::row_sample(std::int64_t k, int uav) const {
  if (!config_.lockstep) {
    const auto it = latest_rows_.find(uav);
    return it == latest_rows_.end() ? nullptr : &it->second;
  }
  const auto t = rows_.find(k);
  if (t == rows_.end()) return nullptr;
  const auto it = t->second.find(uav);
  return it == t->second.end() ? nullptr : &it->second;
}

const DistanceRow* Inbox::row(std::int64_t k, int uav) const {
  const RowSample* s = row_sample(k, uav);
  return s == nullptr ? nullptr : &s->row;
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
  return config_.lockstep || it == latest_rows_.end() ? -1 : it->second.tick;
}

std::int64_t Inbox::newest_pose_tick(int uav) const {
  const auto it = latest_poses_.find(uav);
  return config_.lockstep || it == latest_poses_.end() ? -1 : it->second.first;
}

}  // namespace swarm::middleware
