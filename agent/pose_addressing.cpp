#include "agent/pose_addressing.hpp"

#include <algorithm>

#include "common/scenario.hpp"

namespace swarm::middleware {

PoseAddressing::PoseAddressing(const AgentCore& core) : core_(core) {}

std::vector<int> PoseAddressing::initial_recipients() {
  const Scenario& scenario = core_.scenario();
  std::vector<DistanceRow> table;
  table.reserve(scenario.uavs.size());
  for (const UavSpec& u : scenario.uavs) {
    table.push_back(AgentCore(scenario, u.id).own_row(0.0, initial_state(u)));
  }
  const auto own = std::find_if(table.begin(), table.end(),
                                [this](const DistanceRow& r) { return r.uav_id == core_.uav_id(); });
  if (own == table.end()) return {};
  const std::vector<int> peers = core_.pose_peers(table, own->gamma);
  if (auto r = recipients_.update(0, peers)) return *r;
  return {};
}

std::optional<std::vector<int>> PoseAddressing::update(std::int64_t k,
                                                       std::span<const DistanceRow> table,
                                                       const Eigen::Vector3d& own_gamma) {
  std::vector<int> upcoming = core_.upcoming_pose_peers(
      table, previous_gamma_, own_gamma, static_cast<double>(PoseRecipients::kLeadTicks));
  // Growing: address the UAVs of kGrowthLead leads at once, so that a swarm whose relative
  // motion ramps up (UAVs fanning out at the start) re-addresses a few times, not every tick.
  const std::vector<int> current = recipients_.recipients();
  const bool grows = std::any_of(upcoming.begin(), upcoming.end(), [&](int id) {
    return !std::binary_search(current.begin(), current.end(), id);
  });
  if (grows) {
    upcoming = core_.upcoming_pose_peers(
        table, previous_gamma_, own_gamma,
        static_cast<double>(kGrowthLead * PoseRecipients::kLeadTicks));
  }
  previous_gamma_.clear();
  for (const DistanceRow& row : table) previous_gamma_[row.uav_id] = row.gamma;
  return recipients_.update(k, upcoming);
}

}  // namespace swarm::middleware
