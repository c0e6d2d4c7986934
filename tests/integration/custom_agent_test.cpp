// A user's own agent (agent/examples/custom_agent.cpp: nearest-target allocator, saturated
// controller, a few dozen lines on the public SwarmAgent library) flies in a swarm beside
// stock agents: the run completes, its control respects its own limit, and the sim notices
// that it assigns differently from the stock agents (assignment_mismatch_ticks > 0: the one
// run that shows the detector firing; measured 1,614 of 2,001 ticks at t_end = 20).
#include "tests/integration/swarm_test_support.hpp"

namespace swarm::testing {
namespace {

TEST(CustomAgent, FliesBesideStockAgents) {
  // Short runs (ASan) still need the part where the assignments differ: from t ~ 3.9 s on.
  const std::vector<std::string> sets{short_runs() ? "t_end=8" : "t_end=20"};
  LocalSwarm swarm("custom_agent", test_domain(17));
  swarm.start_sim("paper_fig5", sets, {"--quiet"});
  swarm.start_agent(1);
  swarm.start_agent(2);
  swarm.start_agent(3, "custom_agent");
  ASSERT_EQ(swarm.wait_all(300s), 0) << read_file(swarm.dir() / "logs" / "sim.log");
  for (int id : {1, 2, 3}) {
    EXPECT_EQ(swarm.agent(id).wait_for(1s), 0) << read_file(swarm.agent_log(id));
  }
  const nlohmann::json s = swarm.summary();
  EXPECT_EQ(s["status"], "completed");
  EXPECT_EQ(s["distributed"]["losses"].size(), 0u);
  // The example clamps every |u_i| to 20; the stock controller uses far more early on.
  EXPECT_LE(s["uavs"][2]["max_abs_u"].get<double>(), 20.0 + 1e-12);
  EXPECT_GT(s["uavs"][0]["max_abs_u"].get<double>(), 20.0);
  // Nearest-target: UAV 3 flies to a target where the greedy allocation sends it to the
  // centroid, and its digest is that of its own allocation.
  const auto mismatch = s["distributed"]["assignment_mismatch_ticks"].get<std::int64_t>();
  EXPECT_GT(mismatch, 0) << "the sim did not notice the custom agent's assignment";
  EXPECT_LE(mismatch, s["ticks"].get<std::int64_t>());
  std::cout << "[ measured ] assignment mismatch at " << mismatch << " of " << s["ticks"]
            << " ticks\n";
}

}  // namespace
}  // namespace swarm::testing
