#include "sim/distributed_summary.hpp"

#include <algorithm>
#include <string>

namespace swarm {

void LatencyLog::push(double ms) {
  ++count_;
  if (count_ == 1 || ms > max_) max_ = ms;
  if (samples_.size() < kCapacity) {
    samples_.push_back(ms);
    return;
  }
  rng_ += 0x9e3779b97f4a7c15ULL;  // splitmix64
  std::uint64_t z = rng_;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  const std::uint64_t slot = z % count_;  // keep this sample with probability kCapacity / count
  if (slot < kCapacity) samples_[static_cast<std::size_t>(slot)] = ms;
}

nlohmann::json distributed_summary(const DistributedRunStats& s) {
  std::vector<double> lat = s.tick_latency_ms.samples();
  std::sort(lat.begin(), lat.end());
  auto pct = [&](double p) {
    return lat.empty() ? 0.0 : lat[static_cast<std::size_t>(p * static_cast<double>(lat.size() - 1))];
  };
  nlohmann::json losses = nlohmann::json::array();
  for (const AgentLoss& l : s.losses) {
    losses.push_back({{"uav", l.uav}, {"tick", l.tick}, {"t", l.t}, {"silent_s", l.silent_s}});
  }
  nlohmann::json missed_by_uav = nlohmann::json::object();
  std::uint64_t missed_total = 0;
  for (const auto& [uav, missed] : s.missed_controls) {
    missed_total += missed;
    if (missed) missed_by_uav[std::to_string(uav)] = missed;
  }
  nlohmann::json tables = {{"age_limit_ticks", s.age_limit_ticks}};
  s.tables.write(tables);
  return {
      {"run_id", s.run_id},
      {"domain", s.domain},
      {"liveliness_lease_s", s.liveliness_lease_s},
      {"heartbeat_period_s", s.heartbeat_period_s},
      {"agents", s.agents},
      {"join_s", s.join_s},
      {"wall_s", s.wall_s},
      {"ticks_per_s", static_cast<double>(s.ticks) / s.wall_s},
      {"tick_latency_ms", {{"p50", pct(0.5)}, {"p99", pct(0.99)}, {"max", s.tick_latency_ms.max()}}},
      {"losses", losses},
      {"rounds_repeated", s.rounds_repeated},
      {"assignment_mismatch_ticks", s.assignment_mismatch_ticks},
      {"missed_controls", missed_total},
      {"missed_controls_by_uav", missed_by_uav},
      {"missed_fraction", static_cast<double>(missed_total) /
                              std::max<double>(1.0, static_cast<double>(s.ticks * s.agents))},
      {"late_controls", s.late_controls},
      {"tables", tables},
      {"lease_flaps", s.lease_flaps},
      {"rejected_controls",
       {{"nonfinite", s.rejected_controls.nonfinite},
        {"unknown_id", s.rejected_controls.unknown_id},
        {"not_owner", s.rejected_controls.not_owner},
        {"future", s.rejected_controls.future},
        {"malformed", s.rejected_controls.malformed}}},
      {"rejected_claims",
       {{"unknown_id", s.rejected_claims.unknown_id},
        {"taken", s.rejected_claims.taken},
        {"second_seat", s.rejected_claims.second_seat}}}};
}

}  // namespace swarm
