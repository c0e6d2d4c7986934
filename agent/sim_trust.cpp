#include "agent/sim_trust.hpp"

#include <cstdio>

namespace swarm::middleware {

SimSource SimPin::offer_scenario(std::uint64_t run_id, const SenderKey& from) {
  if (sim_) return check(run_id, from);
  if (expected_ && run_id != *expected_) return SimSource::kOtherRun;
  sim_ = from;
  run_id_ = run_id;
  return SimSource::kAccepted;
}

SimSource SimPin::check(std::uint64_t run_id, const SenderKey& from) const {
  if (!sim_) return SimSource::kNotSim;
  if (run_id != run_id_) return SimSource::kOtherRun;
  return from == *sim_ ? SimSource::kAccepted : SimSource::kNotSim;
}

std::string describe(const SenderKey& participant) {
  std::string out;
  for (std::uint8_t b : participant) {
    char hex[4];
    std::snprintf(hex, sizeof hex, "%02x", static_cast<unsigned>(b));
    if (!out.empty()) out += '.';
    out += hex;
  }
  return out;
}

RosterCheck check_roster(const std::vector<int>& roster, const std::set<int>& known_ids) {
  if (roster.size() > known_ids.size()) return RosterCheck::kTooLong;
  for (std::size_t i = 0; i < roster.size(); ++i) {
    if (i > 0 && roster[i] <= roster[i - 1]) return RosterCheck::kNotIncreasing;
    if (known_ids.count(roster[i]) == 0) return RosterCheck::kUnknownId;
  }
  return RosterCheck::kOk;
}

const char* to_string(RosterCheck check) {
  switch (check) {
    case RosterCheck::kOk: return "ok";
    case RosterCheck::kNotIncreasing: return "roster not strictly increasing";
    case RosterCheck::kUnknownId: return "roster with an unknown uav id";
    case RosterCheck::kTooLong: return "roster longer than the scenario's UAVs";
  }
  return "?";
}

}  // namespace swarm::middleware
