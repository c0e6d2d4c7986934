#include "middleware/qos_sizing.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace swarm::middleware {

RunMode parse_run_mode(std::string_view s) {
  if (s == "lockstep") return RunMode::kLockstep;
  if (s == "realtime") return RunMode::kRealtime;
  throw std::invalid_argument("run mode must be 'lockstep' or 'realtime', got '" +
                              std::string(s) + "'");
}

std::string_view to_string(RunMode m) {
  return m == RunMode::kLockstep ? "lockstep" : "realtime";
}

double heartbeat_period_for(int num_uavs, RunMode mode, bool over_interface) {
  if (mode == RunMode::kRealtime) return kRealtimeHeartbeatS;
  const double n = static_cast<double>(num_uavs);
  const double floor = over_interface ? kLockstepInterfaceHeartbeatFloorS : kLockstepHeartbeatFloorS;
  return std::max(floor, n * n * kLockstepHeartbeatPerPairS);
}

double liveliness_lease_for(int num_uavs) {
  return std::max(kLivelinessLeaseS, static_cast<double>(num_uavs) / 30.0);
}

}  // namespace swarm::middleware
