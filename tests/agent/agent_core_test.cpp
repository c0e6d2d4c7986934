// The stock agent's decision equals the in-process simulator's, bit for bit, when it is
// given what the wire carries: the tick's distance table and the poses of its pose peers.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "agent/agent_core.hpp"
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
      const auto peers = agents[i].pose_peers(table, table[table.size() - 1 - i].gamma);
      std::vector<NeighbourBody> neighbours;
      for (int id : peers) neighbours.push_back(poses.at(id));
      peer_total += peers.size();
      pairs_total += agents.size() - 1;
      const auto d = agents[i].decide(plant.time(), v.x, table, neighbours);
      ASSERT_EQ(d.guidance.control.u, controls[i]) << name << " tick " << k << " uav " << v.id;
      ASSERT_EQ(d.guidance.target_index, record.uavs[i].target_index);
    }
    plant.step(controls);
  }
  if (s.params.repulsion != RepulsionProfile::kNone && agents.size() > 10) {
    EXPECT_LT(peer_total, pairs_total);  // pose exchange is not all-to-all
  }
}

TEST(AgentCore, MatchesInProcessOnPaperFig5) { expect_agents_match_in_process("paper_fig5", 800); }
TEST(AgentCore, MatchesInProcessOnPaperFig4) { expect_agents_match_in_process("paper_fig4", 800); }
TEST(AgentCore, MatchesInProcessOnSwarm) { expect_agents_match_in_process("swarm_24x4", 600); }

TEST(AgentCore, UnknownIdIsRejected) {
  const Scenario s = load_scenario("paper_fig5");
  EXPECT_THROW(AgentCore(s, 99), std::invalid_argument);
}

}  // namespace
}  // namespace swarm
