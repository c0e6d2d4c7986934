// The stock agent's decision equals the in-process simulator's, bit for bit, when it is
// given what the wire carries: the tick's distance table and the poses of its pose peers.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "agent/agent_core.hpp"
#include "agent/pose_recipients.hpp"
#include "common/repulsion.hpp"
#include "sim/plant.hpp"
#include "sim/swarm_guidance.hpp"

namespace swarm {
namespace {

void expect_agents_match_in_process(const std::string& name, int ticks) {
  const Scenario s = load_scenario(name, {{"t_end", "40"}});
  Plant plant(s);
  SwarmGuidance guidance(s);
  std::vector<AgentCore> agents;
  for (const UavSpec& u : s.uavs) agents.emplace_back(s, u.id);
  TickRecord record;
  std::vector<InputVector> controls;
  std::size_t peer_total = 0, pairs_total = 0;
  std::map<int, Eigen::Vector3d> previous_gamma;
  // (agent, peer) -> first tick of the current streak in upcoming_pose_peers; pairs that
  // were peers at the previous tick.
  std::map<std::pair<int, int>, int> announced_since;
  std::set<std::pair<int, int>> peer_before;
  std::size_t new_pairs = 0, new_pairs_announced_early = 0;
  for (int k = 0; k < ticks; ++k) {
    guidance.decide(plant, record, controls);
    // What the agents would publish and receive.
    std::vector<DistanceRow> table;
    std::map<int, NeighbourBody> poses;
    for (const PlantVehicle& v : plant.vehicles()) {
      const AgentCore& a = agents[table.size()];
      table.push_back(a.own_row(plant.time(), v.x));
      poses[v.id] = as_neighbour(v.id, v.x, a.config().sensor);
    }
    std::reverse(table.begin(), table.end());  // arrival order must not matter
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const PlantVehicle& v = plant.vehicles()[i];
      const auto& own_gamma = table[table.size() - 1 - i].gamma;
      const auto peers = agents[i].pose_peers(table, own_gamma);
      const auto upcoming = agents[i].upcoming_pose_peers(
          table, previous_gamma, own_gamma, static_cast<double>(middleware::PoseRecipients::kLeadTicks));
      ASSERT_TRUE(std::includes(upcoming.begin(), upcoming.end(), peers.begin(), peers.end()))
          << name << " tick " << k << " uav " << v.id << ": upcoming peers must hold the peers";
      std::map<std::pair<int, int>, int> announced_now;
      for (int id : upcoming) {
        const auto key = std::make_pair(v.id, id);
        const auto since = announced_since.find(key);
        announced_now[key] = since == announced_since.end() ? k : since->second;
      }
      for (int id : peers) {
        const auto key = std::make_pair(v.id, id);
        if (k == 0 || peer_before.count(key) != 0) continue;
        ++new_pairs;  // became a peer at tick k: how long was it announced?
        const auto since = announced_since.find(key);
        if (since != announced_since.end() && k - since->second >= 5) ++new_pairs_announced_early;
      }
      for (auto it = announced_since.begin(); it != announced_since.end();) {
        it = it->first.first == v.id ? announced_since.erase(it) : std::next(it);
      }
      announced_since.insert(announced_now.begin(), announced_now.end());
      for (auto it = peer_before.begin(); it != peer_before.end();) {
        it = it->first == v.id ? peer_before.erase(it) : std::next(it);
      }
      for (int id : peers) peer_before.insert({v.id, id});
      std::vector<NeighbourBody> neighbours;
      for (int id : peers) neighbours.push_back(poses.at(id));
      peer_total += peers.size();
      pairs_total += agents.size() - 1;
      const auto d = agents[i].decide(plant.time(), v.x, table, neighbours);
      ASSERT_EQ(d.guidance.control.u, controls[i]) << name << " tick " << k << " uav " << v.id;
      ASSERT_EQ(d.guidance.target_index, record.uavs[i].target_index);
    }
    previous_gamma.clear();
    for (const DistanceRow& row : table) previous_gamma[row.uav_id] = row.gamma;
    plant.step(controls);
  }
  // Pairs that became peers during the run were (nearly all) announced >= 5 ticks ahead.
  if (new_pairs > 0) {
    EXPECT_GE(static_cast<double>(new_pairs_announced_early), 0.9 * static_cast<double>(new_pairs))
        << name << ": " << new_pairs_announced_early << " of " << new_pairs
        << " new pose peers were announced ahead";
  }
  if (s.params.repulsion != RepulsionProfile::kNone && agents.size() > 10) {
    EXPECT_GT(new_pairs, 0u) << name << ": no pair became pose peers; the check above is void";
    EXPECT_LT(peer_total, pairs_total);  // pose exchange is not all-to-all
  }
}

TEST(AgentCore, MatchesInProcessOnPaperFig5) { expect_agents_match_in_process("paper_fig5", 800); }
TEST(AgentCore, MatchesInProcessOnPaperFig4) { expect_agents_match_in_process("paper_fig4", 800); }
TEST(AgentCore, MatchesInProcessOnSwarm) { expect_agents_match_in_process("swarm_24x4", 600); }

// Two UAVs just beyond repulsion reach: announced ahead only when their separation shrinks.
TEST(AgentCore, UpcomingPosePeersExtrapolateTheSeparation) {
  const Scenario s = load_scenario("paper_fig5");
  ASSERT_GE(s.uavs.size(), 2u);
  const AgentCore a(s, s.uavs[0].id);
  const int other = s.uavs[1].id;
  const double z = 50.0;
  const double reach = repulsion_cutoff(a.config().repulsion) + 2.0 * a.config().sensor.c * z;
  const Eigen::Vector3d own(0.0, 0.0, z);
  auto row = [](int id, const Eigen::Vector3d& g) { return DistanceRow{id, true, g, {1.0}}; };
  const std::vector<DistanceRow> table = {row(s.uavs[0].id, own),
                                          row(other, Eigen::Vector3d(reach + 5.0, 0.0, z))};
  EXPECT_TRUE(a.pose_peers(table, own).empty());
  // No previous footprints: nothing to extrapolate.
  EXPECT_TRUE(a.upcoming_pose_peers(table, {}, own, 50.0).empty());
  // Standing still, or flying in formation: the separation does not change.
  EXPECT_TRUE(a.upcoming_pose_peers(table, {{s.uavs[0].id, own}, {other, table[1].gamma}}, own, 50.0)
                  .empty());
  const Eigen::Vector3d step(1.0, 0.5, 0.0);
  EXPECT_TRUE(a.upcoming_pose_peers(table, {{s.uavs[0].id, own - step}, {other, table[1].gamma - step}},
                                    own, 50.0)
                  .empty());
  // Closing at 0.2 m per tick: within 50 ticks it covers 10 m > 5 m.
  const std::map<int, Eigen::Vector3d> closing = {{s.uavs[0].id, own},
                                                  {other, table[1].gamma + Eigen::Vector3d(0.2, 0, 0)}};
  EXPECT_EQ(a.upcoming_pose_peers(table, closing, own, 50.0), std::vector<int>{other});
  EXPECT_TRUE(a.upcoming_pose_peers(table, closing, own, 10.0).empty());  // 2 m < 5 m
}

TEST(AgentCore, UnknownIdIsRejected) {
  const Scenario s = load_scenario("paper_fig5");
  EXPECT_THROW(AgentCore(s, 99), std::invalid_argument);
}

}  // namespace
}  // namespace swarm
