#include "agent/agent_core.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/neighbour_candidates.hpp"

namespace swarm {

AgentCore::AgentCore(const Scenario& scenario, int uav_id)
    : scenario_(scenario),
      uav_id_(uav_id),
      config_(GuidanceConfig::from_scenario(scenario)),
      cutoff_(repulsion_cutoff(config_.repulsion)) {
  const auto it = std::find_if(scenario_.uavs.begin(), scenario_.uavs.end(),
                               [&](const UavSpec& u) { return u.id == uav_id; });
  if (it == scenario_.uavs.end()) {
    throw std::invalid_argument("uav id " + std::to_string(uav_id) + " is not in scenario " +
                                scenario_.name);
  }
  altitude_cmd_ = it->altitude_cmd;
}

DistanceRow AgentCore::own_row(double t, const StateVector& x) const {
  const TargetField field = evaluate_targets(scenario_, t);
  const Eigen::Vector3d gamma = footprint_output(x, config_.sensor);
  DistanceReport report = make_distance_report(uav_id_, gamma, field);
  return DistanceRow{uav_id_, report.inside_area, gamma, std::move(report.distances)};
}

std::vector<int> AgentCore::pose_peers(std::span<const DistanceRow> table,
                                       const Eigen::Vector3d& own_gamma) const {
  std::vector<int> peers;
  for (const DistanceRow& row : table) {
    if (row.uav_id == uav_id_) continue;
    if (may_be_neighbours(own_gamma, row.gamma, config_.sensor.c, cutoff_)) {
      peers.push_back(row.uav_id);
    }
  }
  std::sort(peers.begin(), peers.end());
  return peers;
}

std::vector<int> AgentCore::upcoming_pose_peers(
    std::span<const DistanceRow> table, const std::map<int, Eigen::Vector3d>& previous_gamma,
    const Eigen::Vector3d& own_gamma, double lead_ticks) const {
  std::vector<int> peers;
  if (!(cutoff_ > 0.0)) return peers;
  const auto own_previous = previous_gamma.find(uav_id_);
  for (const DistanceRow& row : table) {
    if (row.uav_id == uav_id_) continue;
    double widening = 0.0;
    if (const auto previous = previous_gamma.find(row.uav_id);
        own_previous != previous_gamma.end() && previous != previous_gamma.end()) {
      const Eigen::Vector3d change =
          (own_gamma - row.gamma) - (own_previous->second - previous->second);
      widening = std::max(lead_ticks, 0.0) * change.norm();
    }
    if (may_be_neighbours(own_gamma, row.gamma, config_.sensor.c, cutoff_ + widening)) {
      peers.push_back(row.uav_id);
    }
  }
  std::sort(peers.begin(), peers.end());
  return peers;
}

AgentCore::Decision AgentCore::decide(double t, const StateVector& x,
                                      std::span<const DistanceRow> table,
                                      std::span<const NeighbourBody> neighbours) const {
  std::vector<DistanceReport> reports;
  reports.reserve(table.size());
  for (const DistanceRow& row : table) {
    reports.push_back(DistanceReport{row.uav_id, row.inside_area, row.distances});
  }
  Decision d;
  d.assignment = assign(config_.assignment, reports, config_.num_targets);
  const TargetField field = evaluate_targets(scenario_, t);
  d.guidance = compute_guidance(uav_id_, altitude_cmd_, x, d.assignment.target_of(uav_id_), field,
                                neighbours, config_);
  return d;
}

}  // namespace swarm
