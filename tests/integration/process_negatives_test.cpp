// swarm-sim and swarm-agent refusing bad input as real processes: argument errors (exit 2,
// the option named), a bad scenario (exit 2), and DDS profiles that are missing or would use
// every network interface (refused before any participant exists: exit 1 with the reason).
// No case writes an output file.
#include <fstream>

#include "tests/integration/swarm_test_support.hpp"

namespace swarm::testing {
namespace {

struct Refusal {
  std::string name;
  std::string binary;              // swarm-sim | swarm-agent
  std::vector<std::string> args;   // after the binary; "{dir}" = the test's folder
  int exit_code;
  std::string says;                // the log must contain this
};

void PrintTo(const Refusal& r, std::ostream* os) { *os << r.name; }

class ProcessRefuses : public ::testing::TestWithParam<Refusal> {};

// A Fast DDS profile that leaves the builtin transports on (every interface, multicast).
constexpr const char* kEveryInterfaceProfile = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="everywhere" is_default_profile="true">
      <rtps><name>everywhere</name></rtps>
    </participant>
  </profiles>
</dds>
)";

TEST_P(ProcessRefuses, WithExitCodeAndReason) {
  const Refusal& r = GetParam();
  const auto dir = test_dir("refuse_" + r.name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "everywhere.xml") << kEveryInterfaceProfile;
  std::vector<std::string> argv{(bin_dir() / r.binary).string()};
  for (std::string a : r.args) {
    if (const auto at = a.find("{dir}"); at != std::string::npos) a.replace(at, 5, dir.string());
    argv.push_back(a);
  }
  // Every case that gets as far as a domain uses this test's own.
  argv.push_back("--domain");
  argv.push_back(std::to_string(test_domain(20)));
  const auto log = dir / "process.log";
  ChildProcess p(argv, log);
  const auto rc = p.wait_for(60s);
  ASSERT_TRUE(rc.has_value()) << r.binary << " did not exit";
  EXPECT_EQ(*rc, r.exit_code) << read_file(log);
  EXPECT_NE(read_file(log).find(r.says), std::string::npos)
      << "wanted \"" << r.says << "\" in:\n" << read_file(log);
  EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "a refused run left its output folder";
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

const std::string kOut = "{dir}/out";

INSTANTIATE_TEST_SUITE_P(
    BadInput, ProcessRefuses,
    ::testing::Values(
        Refusal{"sim_every_zero", "swarm-sim", {"paper_fig5", "--out", kOut, "--every", "0"}, 2, "--every"},
        Refusal{"sim_every_negative", "swarm-sim", {"paper_fig5", "--out", kOut, "--every", "-1"}, 2, "--every"},
        Refusal{"sim_mode", "swarm-sim", {"paper_fig5", "--out", kOut, "--mode", "bogus"}, 2, "--mode"},
        Refusal{"sim_max_rate_negative", "swarm-sim", {"paper_fig5", "--out", kOut, "--max-rate", "-1"}, 2, "--max-rate"},
        Refusal{"sim_max_rate_realtime", "swarm-sim",
                {"paper_fig5", "--out", kOut, "--mode", "realtime", "--max-rate", "50"}, 2,
                "is a lockstep option"},
        Refusal{"sim_join_timeout", "swarm-sim", {"paper_fig5", "--out", kOut, "--join-timeout", "0"}, 2, "--join-timeout"},
        Refusal{"sim_stall_timeout", "swarm-sim", {"paper_fig5", "--out", kOut, "--stall-timeout", "-2"}, 2, "--stall-timeout"},
        Refusal{"sim_unknown_option", "swarm-sim", {"paper_fig5", "--out", kOut, "--frobnicate"}, 2, "--frobnicate"},
        Refusal{"sim_set_unknown", "swarm-sim", {"paper_fig5", "--out", kOut, "--set", "nonsense=1"}, 2, "nonsense"},
        Refusal{"sim_set_bad_value", "swarm-sim", {"paper_fig5", "--out", kOut, "--set", "kappa=abc"}, 2, "kappa"},
        Refusal{"sim_no_such_scenario", "swarm-sim", {"no_such_scenario", "--out", kOut}, 2, "no_such_scenario"},
        Refusal{"sim_missing_profile", "swarm-sim",
                {"paper_fig5", "--out", kOut, "--dds-profile", "{dir}/missing.xml"}, 2,
                "File does not exist: "},  // refused while parsing the arguments: bad input
        Refusal{"sim_every_interface_profile", "swarm-sim",
                {"paper_fig5", "--out", kOut, "--dds-profile", "{dir}/everywhere.xml"}, 1,
                "builtin transports"},
        Refusal{"agent_no_id", "swarm-agent", {}, 2, "--id is required"},
        Refusal{"agent_bad_id", "swarm-agent", {"--id", "one"}, 2, "--id"},
        Refusal{"agent_sim_timeout", "swarm-agent", {"--id", "1", "--sim-timeout", "-1"}, 2, "--sim-timeout"},
        Refusal{"agent_join_timeout", "swarm-agent", {"--id", "1", "--join-timeout", "0"}, 2, "--join-timeout"},
        Refusal{"agent_unknown_option", "swarm-agent", {"--id", "1", "--frobnicate"}, 2, "--frobnicate"},
        Refusal{"agent_every_interface_profile", "swarm-agent",
                {"--id", "1", "--dds-profile", "{dir}/everywhere.xml"}, 1, "builtin transports"}),
    [](const auto& info) { return info.param.name; });

// Domains out of range are refused by both (the test's own --domain is appended last, so
// these pass theirs after it).
TEST(ProcessRefuses, DomainOutOfRange) {
  for (const char* binary : {"swarm-sim", "swarm-agent"}) {
    SCOPED_TRACE(binary);
    const auto dir = test_dir(std::string("refuse_domain_") + binary);
    std::filesystem::remove_all(dir);
    std::vector<std::string> argv{(bin_dir() / binary).string(), "--domain", "232"};
    if (std::string(binary) == "swarm-agent") argv.insert(argv.end(), {"--id", "1"});
    else argv.insert(argv.end(), {"paper_fig5", "--out", (dir / "out").string()});
    ChildProcess p(argv, dir / "process.log");
    const auto rc = p.wait_for(60s);
    ASSERT_TRUE(rc.has_value());
    EXPECT_EQ(*rc, 2) << read_file(dir / "process.log");
    EXPECT_NE(read_file(dir / "process.log").find("--domain"), std::string::npos)
        << read_file(dir / "process.log");
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
  }
}

}  // namespace
}  // namespace swarm::testing
