// Distributed lockstep == in-process: every shipped scenario flown by one swarm-sim and one
// swarm-agent process per UAV over Fast DDS (loopback, its own domain) gives the same
// trajectories to 1e-9 (paper_fig5: byte-identical trajectory.csv, the claim of README.md and
// docs/cli.md), and at every tick all agents agree on the assignment.
#include <fstream>

#include "tests/integration/swarm_test_support.hpp"

namespace swarm::testing {
namespace {

struct EqualityCase {
  EqualityCase(std::string name, std::vector<std::string> run_sets, int offset, bool bytes = false,
               std::string links_section = {})
      : scenario(std::move(name)), sets(std::move(run_sets)), domain_offset(offset),
        byte_identical(bytes), links(std::move(links_section)) {}
  std::string scenario;
  std::vector<std::string> sets;  // run lengths kept inside the suite's budget
  int domain_offset;  // test_domain(domain_offset)
  bool byte_identical = false;  // trajectory.csv equal byte for byte, not only to 1e-9
  std::string links;  // non-empty: the scenario with this `links:` section (MODEL.md §10)
};

// The shipped scenario `name` with a `links:` section (YAML flow map) in `dir`.
std::string with_links(const std::string& name, const std::string& links, const std::filesystem::path& dir) {
  const auto text = builtin_scenario_text(name);
  if (!text) throw std::invalid_argument("no shipped scenario " + name);
  const auto path = dir / (name + "_links.yaml");
  std::ofstream(path) << *text << "\nlinks: " << links << "\n";
  return path.string();
}

// CTest names and failure messages show the scenario, not the struct's bytes.
void PrintTo(const EqualityCase& c, std::ostream* os) { *os << c.scenario; }

class LockstepEquality : public ::testing::TestWithParam<EqualityCase> {};

TEST_P(LockstepEquality, TrajectoriesAgreeWithInProcess) {
  const EqualityCase& c = GetParam();
  std::vector<std::string> sets = c.sets;
  if (short_runs()) sets = {"t_end=3"};
  LocalSwarm swarm("equality_" + c.scenario + (c.links.empty() ? "" : "_links"),
                   test_domain(c.domain_offset));
  const std::string scenario = c.links.empty() ? c.scenario : with_links(c.scenario, c.links, swarm.dir());
  const Scenario s = load_scenario(scenario);
  swarm.start_sim(scenario, sets, {"--quiet"});
  for (const UavSpec& u : s.uavs) swarm.start_agent(u.id);
  const auto rc = swarm.wait_all(600s);
  ASSERT_TRUE(rc.has_value()) << "swarm-sim did not finish";
  ASSERT_EQ(*rc, 0) << read_file(swarm.dir() / "logs" / "sim.log");
  for (const UavSpec& u : s.uavs) {
    EXPECT_TRUE(wait_for_text(swarm.agent_log(u.id), "run finished", 1s)) << "agent " << u.id;
  }

  const auto ref_dir = swarm.dir() / "in_process";
  const nlohmann::json ref = run_in_process_reference(scenario, sets, ref_dir);
  EXPECT_TRUE(csv_files_agree(ref_dir / "trajectory.csv", swarm.out() / "trajectory.csv", 1e-9));
  if (c.byte_identical) {
    EXPECT_TRUE(files_identical(ref_dir / "trajectory.csv", swarm.out() / "trajectory.csv"));
  }
  const nlohmann::json dist = swarm.summary();
  ASSERT_FALSE(dist.is_null());
  EXPECT_EQ(dist["distributed"]["assignment_mismatch_ticks"], 0);
  EXPECT_EQ(dist["distributed"]["losses"].size(), 0u);
  EXPECT_EQ(dist["status"], ref["status"]);
  EXPECT_EQ(dist["collision"], ref["collision"]);
  EXPECT_TRUE(numbers_agree(dist["min_pair_distance"]["value"].get<double>(),
                            ref["min_pair_distance"]["value"].get<double>(), 1e-9,
                            "min_pair_distance.value"));
  for (std::size_t i = 0; i < s.uavs.size(); ++i) {
    EXPECT_EQ(dist["uavs"][i]["final_assignment"], ref["uavs"][i]["final_assignment"]);
  }
  // Emulated links: every agent heard what the in-process UAV heard, and decided the same.
  ASSERT_EQ(dist.contains("links"), s.links.has_value());
  if (s.links) {
    EXPECT_EQ(dist["links"], ref["links"]);
    EXPECT_EQ(dist["distributed"]["tables"]["incomplete_table_decisions"],
              ref["links"]["incomplete_table_decisions"]);
  }
}

INSTANTIATE_TEST_SUITE_P(
    ShippedScenarios, LockstepEquality,
    ::testing::Values(EqualityCase{"paper_fig2", {}, 0}, EqualityCase{"paper_fig3", {}, 1},
                      EqualityCase{"paper_fig4", {}, 2}, EqualityCase{"paper_fig5", {}, 3, true},
                      EqualityCase{"moving_targets", {"t_end=40"}, 4},
                      EqualityCase{"swarm_24x4", {"t_end=5"}, 5},
                      // Vehicle limits and obstacles (MODEL.md §11-§12) cross the wire only
                      // inside ScenarioInfo's scenario text. Domains 4 and 5 again: the cases
                      // of this suite run one after another (RUN_SERIAL).
                      EqualityCase{"obstacles_static", {"t_end=25"}, 4},
                      EqualityCase{"obstacles_moving", {"t_end=10"}, 5},
                      // Per-UAV limits: each agent resolves its own from the same text.
                      EqualityCase{"mixed_limits", {"t_end=20"}, 4},
                      // Emulated links (MODEL.md §10), applied by each receiving agent:
                      // loss, a 1-tick delay and a range that splits the swarm in two ...
                      EqualityCase{"range_split", {"t_end=20"}, 0},
                      // ... and links lossy enough that the agents disagree and conflict.
                      EqualityCase{"paper_fig5", {}, 1, true,
                                   "{loss: 0.3, delay_ticks: 3, range_m: 150.0, seed: 12345}"}),
    [](const auto& info) {
      return info.param.scenario + (info.param.links.empty() ? "" : "_links");
    });

}  // namespace
}  // namespace swarm::testing
