// The bare pattern's pose schedule: what swarm-agent's own calls give for a scenario, written
// and read back unchanged; malformed text is refused with its line.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "agent/agent_core.hpp"
#include "bench/pose_schedule.hpp"

namespace swarm::bench {
namespace {

TEST(PoseSchedule, ScenarioScheduleIsConsistentAndRoundTrips) {
  const Scenario s = load_scenario("swarm_24x4", {{"t_end", "10"}});
  const PoseSchedule p = pose_schedule_of(s);
  ASSERT_EQ(p.num_uavs, 24);
  ASSERT_EQ(p.num_ticks, s.params.num_steps() + 1);
  EXPECT_EQ(p.num_targets, static_cast<int>(s.targets.size()));
  ASSERT_EQ(p.steps.size(), 24u);
  std::uint64_t with_peers = 0;
  for (int i = 0; i < p.num_uavs; ++i) {
    ASSERT_EQ(p.steps[static_cast<std::size_t>(i)].size(), static_cast<std::size_t>(p.num_ticks));
    std::vector<int> current = p.initial[static_cast<std::size_t>(i)];
    for (const PoseStep& step : p.steps[static_cast<std::size_t>(i)]) {
      if (step.readdress) current = *step.readdress;
      // Every pose this agent needs comes from an agent addressed to it: peers are symmetric,
      // so its own recipients cover its peers.
      EXPECT_TRUE(std::includes(current.begin(), current.end(), step.peers.begin(), step.peers.end()));
      with_peers += step.peers.empty() ? 0 : 1;
    }
  }
  EXPECT_GT(with_peers, 0u);
  EXPECT_GT(p.pose_deliveries(), 0u);
  EXPECT_GT(p.mean_pose_peers(), 0.0);

  std::stringstream text;
  write_pose_schedule(p, text);
  const PoseSchedule q = read_pose_schedule(text, "mem");
  EXPECT_EQ(q.num_uavs, p.num_uavs);
  EXPECT_EQ(q.num_ticks, p.num_ticks);
  EXPECT_EQ(q.num_targets, p.num_targets);
  EXPECT_EQ(q.initial, p.initial);
  for (int i = 0; i < p.num_uavs; ++i) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(p.num_ticks); ++k) {
      const PoseStep& a = p.steps[static_cast<std::size_t>(i)][k];
      const PoseStep& b = q.steps[static_cast<std::size_t>(i)][k];
      ASSERT_EQ(a.peers, b.peers);
      ASSERT_EQ(a.readdress, b.readdress);
    }
  }
  EXPECT_EQ(q.pose_deliveries(), p.pose_deliveries());
}

TEST(PoseSchedule, PeersAreThoseTheAgentComputesAtTickZero) {
  const Scenario s = load_scenario("swarm_24x4", {{"t_end", "0.02"}});
  const PoseSchedule p = pose_schedule_of(s);
  std::vector<DistanceRow> table;
  for (const UavSpec& u : s.uavs) table.push_back(AgentCore(s, u.id).own_row(0.0, initial_state(u)));
  for (const UavSpec& u : s.uavs) {
    const auto& row = table[static_cast<std::size_t>(u.id - 1)];
    EXPECT_EQ(p.steps[static_cast<std::size_t>(u.id - 1)][0].peers,
              AgentCore(s, u.id).pose_peers(table, row.gamma));
  }
}

TEST(PoseSchedule, RefusesIdsThatAreNotOneToN) {
  Scenario s = load_scenario("paper_fig5", {{"t_end", "0.1"}});
  s.uavs[1].id = 7;
  EXPECT_THROW(pose_schedule_of(s), std::invalid_argument);
}

TEST(PoseSchedule, MalformedTextNamesItsLine) {
  const std::string head = "dds-swarm pose schedule 1\nuavs 2 ticks 1 targets 1\n";
  auto error_of = [](const std::string& text) -> std::string {
    std::istringstream in(text);
    try {
      read_pose_schedule(in, "f.txt");
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(error_of(head + "-1 1 - 2\n-1 2 - 1\n0 1 2 =\n0 2 1 =\n").substr(0, 8), "no error");
  EXPECT_NE(error_of("something else\n").find("f.txt:1:"), std::string::npos);
  EXPECT_NE(error_of("dds-swarm pose schedule 1\nuavs x\n").find("f.txt:2:"), std::string::npos);
  EXPECT_NE(error_of(head + "-1 1 - 2\n-1 2 - 1\n0 1 3 =\n").find("f.txt:5: bad id list '3'"),
            std::string::npos);
  EXPECT_NE(error_of(head + "-1 1 - 2\n-1 2 - 1\n0 2 1 =\n").find("f.txt:5: expected tick 0 id 1"),
            std::string::npos);
  EXPECT_NE(error_of(head + "-1 1 - 2\n-1 2 - 1\n0 1 2 =\n").find("f.txt:6: unexpected end"),
            std::string::npos);
  EXPECT_NE(error_of(head + "-1 1 - 2,1\n").find("f.txt:3: bad id list"), std::string::npos);
  EXPECT_NE(error_of(head + "-1 1 - 2 extra\n").find("f.txt:3: expected"), std::string::npos);
}

}  // namespace
}  // namespace swarm::bench
