// PoseAddressing: the stock agent's Pose writer is addressed, before the run, to the pose
// peers of the initial states, and every tick to a superset of that tick's pose peers.
#include <gtest/gtest.h>

#include <algorithm>

#include "agent/pose_addressing.hpp"
#include "sim/plant.hpp"
#include "sim/swarm_guidance.hpp"

namespace swarm::middleware {
namespace {

TEST(PoseAddressing, RecipientsCoverTheTicksPeersAndChangeRarely) {
  const Scenario s = load_scenario("swarm_24x4", {{"t_end", "20"}});
  std::vector<AgentCore> cores;
  for (const UavSpec& u : s.uavs) cores.emplace_back(s, u.id);
  std::vector<PoseAddressing> addressing;
  for (const AgentCore& c : cores) addressing.emplace_back(c);
  Plant plant(s);
  SwarmGuidance guidance(s);
  TickRecord record;
  std::vector<InputVector> controls;
  std::uint64_t changes = 0, peer_ticks = 0;
  for (std::int64_t k = 0; k <= s.params.num_steps(); ++k) {
    guidance.decide(plant, record, controls);
    std::vector<DistanceRow> table;
    for (std::size_t i = 0; i < cores.size(); ++i) {
      table.push_back(cores[i].own_row(record.t, plant.vehicles()[i].x));
    }
    for (std::size_t i = 0; i < cores.size(); ++i) {
      const std::vector<int> peers = cores[i].pose_peers(table, table[i].gamma);
      if (k == 0) {
        // Before the run: exactly the peers of the initial states (the plant's tick 0).
        EXPECT_EQ(addressing[i].initial_recipients(), peers) << "uav " << cores[i].uav_id();
      }
      if (addressing[i].update(k, table, table[i].gamma)) ++changes;
      const std::vector<int> r = addressing[i].recipients();
      EXPECT_TRUE(std::includes(r.begin(), r.end(), peers.begin(), peers.end()))
          << "uav " << cores[i].uav_id() << " tick " << k;
      EXPECT_FALSE(std::binary_search(r.begin(), r.end(), cores[i].uav_id()));
      peer_ticks += peers.empty() ? 0 : 1;
    }
    if (k < s.params.num_steps()) plant.step(controls);
  }
  ASSERT_GT(peer_ticks, 0u);  // the scenario has neighbours at all
  // Hysteresis and lead: far fewer re-addressings than ticks with peers.
  EXPECT_LT(changes * 20, peer_ticks) << changes << " changes, " << peer_ticks << " peer ticks";
}

}  // namespace
}  // namespace swarm::middleware
