// middleware/transport_options + transport_cli: the one command-line definition of the
// transport options (CLI11), their validation, to_args() reproducing them, and the port plan.
// Pure: no DDS participant is created.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "middleware/transport_cli.hpp"
#include "middleware/transport_options.hpp"
#include "tests/support/test_dir.hpp"

namespace swarm::middleware {
namespace {

/// Parses `args` (program name excluded) with the one CLI11 definition.
TransportOptions parse(std::vector<std::string> args) {
  CLI::App app;
  TransportOptions o;
  add_transport_options(app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector in reverse
  app.parse(args);
  return o;
}

/// An existing (almost empty) file for --dds-profile in the test's own folder
/// (swarm::testing::TestDir), removed with it at scope exit.
class ProfileFile {
 public:
  ProfileFile() : dir_("profile"), path_(dir_ / "profile.xml") { std::ofstream(path_) << "<dds/>\n"; }
  std::string path() const { return path_.string(); }

 private:
  swarm::testing::TestDir dir_;
  std::filesystem::path path_;
};

TEST(TransportCli, ParsesEveryOption) {
  const auto o = parse({"--domain=7", "--dds-max-participants", "40", "--dds-shm",
                        "--dds-discovery", "server", "--dds-socket-buffer=1048576"});
  EXPECT_EQ(o.domain_id, 7u);
  EXPECT_EQ(o.max_participants_per_host, 40u);
  EXPECT_TRUE(o.shared_memory);
  EXPECT_EQ(o.mode, TransportMode::kLoopback);
  EXPECT_EQ(o.discovery, Discovery::kServer);
  EXPECT_FALSE(o.host_discovery_server);  // only swarm-sim hosts it, never by option
  EXPECT_EQ(o.socket_buffer_bytes, 1048576u);
  EXPECT_NO_THROW(validate(o));

  const auto i = parse({"--dds-interface", "192.0.2.4", "--dds-peer", "192.0.2.5",
                        "--dds-peer", "192.0.2.6"});
  EXPECT_EQ(i.mode, TransportMode::kInterface);
  EXPECT_EQ(i.interface_address, "192.0.2.4");
  EXPECT_EQ(i.peers, (std::vector<std::string>{"192.0.2.5", "192.0.2.6"}));

  const ProfileFile f;
  const auto x = parse({"--dds-profile", f.path(), "--dds-profile-name", "x", "--domain", "9"});
  EXPECT_EQ(x.mode, TransportMode::kXmlProfile);
  EXPECT_EQ(x.profile_file, f.path());
  EXPECT_EQ(x.profile_name, "x");
  EXPECT_EQ(x.domain_id, 9u);
}

TEST(TransportCli, DefaultsAreLoopbackOnDomainZero) {
  const auto o = parse({});
  EXPECT_EQ(o.domain_id, 0u);
  EXPECT_EQ(o.mode, TransportMode::kLoopback);
  EXPECT_EQ(o.max_participants_per_host, kMaxParticipantsPerHost);
  EXPECT_EQ(o.discovery, Discovery::kSimple);
  EXPECT_EQ(o.to_args(), (std::vector<std::string>{"--domain", "0"}));
}

TEST(TransportCli, RejectsBadValuesAndCombinations) {
  const ProfileFile f;
  const std::vector<std::vector<std::string>> bad{
      {"--dds-interface", "192.0.2.4", "--dds-profile", f.path()},
      {"--dds-profile", "/nonexistent/profile.xml"},
      {"--dds-profile-name", "x"},
      {"--dds-peer", "192.0.2.5"},
      {"--dds-interface", "192.0.2.4", "--dds-peer", "bad name"},
      {"--dds-interface", "192.0.2.4", "--dds-peer", "10.0.0"},
      {"--dds-interface", "192.0.2.4", "--dds-peer", "-x"},
      {"--dds-interface", "192.0.2.0/33"},
      {"--dds-interface", "192.0.2.1/24"},
      {"--dds-interface", "0.0.0.0/0"},
      {"--domain", "-1"},
      {"--domain", "seven"},
      {"--domain"},
      {"--domain", std::to_string(kMaxDomainId + 1)},
      {"--dds-interface", "eth0"},
      {"--dds-max-participants", "0"},
      {"--dds-max-participants", "500"},
      {"--dds-discovery", "multicast"},
      {"--dds-discovery", "server", "--dds-interface", "192.0.2.4"},
      {"--dds-shm", "--dds-interface", "192.0.2.4"},
      {"--dds-socket-buffer", "big"},
  };
  for (const auto& args : bad) {
    EXPECT_THROW(parse(args), CLI::ParseError) << args.front() << " " << args.size();
  }
  EXPECT_NO_THROW(parse({"--domain", std::to_string(kMaxDomainId)}));
}

TEST(TransportCli, ReturnsEveryOptionItAdds) {
  CLI::App app;
  TransportOptions o;
  const auto added = add_transport_options(app, o);
  EXPECT_EQ(added.size(), 9u);
  for (const CLI::Option* opt : added) {
    ASSERT_NE(opt, nullptr);
    EXPECT_EQ(opt->get_name().rfind("--", 0), 0u) << opt->get_name();
  }
  CLI::App domain_only;
  TransportOptions d;
  add_domain_option(domain_only, d);
  domain_only.parse("--domain 12", false);
  EXPECT_EQ(d.domain_id, 12u);
  EXPECT_THROW(domain_only.parse("--dds-shm", false), CLI::ParseError);
}

TEST(TransportOptions, ToArgsReproducesTheOptions) {
  const ProfileFile f;
  std::vector<TransportOptions> cases(4);
  cases[0].domain_id = 3;
  cases[1].domain_id = 17;
  cases[1].shared_memory = true;
  cases[1].max_participants_per_host = 12;
  cases[1].discovery = Discovery::kServer;
  cases[1].socket_buffer_bytes = 4u << 20;
  cases[2].mode = TransportMode::kInterface;
  cases[2].interface_address = "10.210.0.2";
  cases[2].peers = {"10.210.0.3", "10.210.0.4"};
  cases[2].max_participants_per_host = 1;
  cases.push_back(cases[2]);  // names and a subnet, forwarded as given (each process resolves)
  cases.back().interface_address = "10.220.0.0/24";
  cases.back().peers = {"sim", "tasks.uav-3", "host-a.local", "10.220.0.9"};
  cases[3].mode = TransportMode::kXmlProfile;
  cases[3].profile_file = f.path();
  cases[3].profile_name = "swarm";
  for (const TransportOptions& want : cases) {
    const auto args = want.to_args();
    ASSERT_GE(args.size(), 2u);
    EXPECT_EQ(args[0], "--domain");
    const TransportOptions got = parse(args);
    EXPECT_EQ(got.domain_id, want.domain_id);
    EXPECT_EQ(got.mode, want.mode);
    EXPECT_EQ(got.interface_address, want.interface_address);
    EXPECT_EQ(got.peers, want.peers);
    EXPECT_EQ(got.profile_file, want.profile_file);
    EXPECT_EQ(got.profile_name, want.profile_name);
    EXPECT_EQ(got.max_participants_per_host, want.max_participants_per_host);
    EXPECT_EQ(got.shared_memory, want.shared_memory);
    EXPECT_EQ(got.socket_buffer_bytes, want.socket_buffer_bytes);
    EXPECT_EQ(got.discovery, want.discovery);
    EXPECT_EQ(got.to_args(), args);
  }
}

TEST(TransportOptions, ValidateChecksWhatTheCommandLineCannot) {
  TransportOptions o;
  EXPECT_NO_THROW(validate(o));
  o.domain_id = kMaxDomainId + 1;  // 7400 + 250 * 232 + 11 + 2 * 119 > 65535
  EXPECT_THROW(validate(o), TransportError);
  o = {};
  o.mode = TransportMode::kInterface;
  for (const char* bad : {"", "0.0.0.0", "eth0", "::1", "10.0.0", "0.0.0.0/0", "10.0.0.1/8"}) {
    o.interface_address = bad;
    EXPECT_THROW(validate(o), TransportError) << bad;
  }
  o.interface_address = "192.0.2.10";
  EXPECT_NO_THROW(validate(o));
  o.peers = {"uav-3", "tasks.uav-3", "host-a.local", "192.0.2.11"};
  EXPECT_NO_THROW(validate(o));
  o.interface_address = "192.0.2.0/24";
  EXPECT_NO_THROW(validate(o));
  for (const char* bad : {"bad name", "uav_3!", "1.2.3", ""}) {
    o.peers = {bad};
    EXPECT_THROW(validate(o), TransportError) << bad;
  }
  o.peers.clear();
  o.interface_address = "192.0.2.10";
  o.shared_memory = true;
  EXPECT_THROW(validate(o), TransportError);
  o = {};
  o.peers = {"192.0.2.11"};  // loopback takes no peers
  EXPECT_THROW(validate(o), TransportError);
  o = {};
  o.mode = TransportMode::kXmlProfile;  // without a file
  EXPECT_THROW(validate(o), TransportError);
}

TEST(TransportOptions, NamesRoundTrip) {
  for (TransportMode m :
       {TransportMode::kLoopback, TransportMode::kInterface, TransportMode::kXmlProfile}) {
    EXPECT_EQ(parse_transport_mode(to_string(m)), m);
  }
  for (Discovery d : {Discovery::kSimple, Discovery::kServer}) {
    EXPECT_EQ(parse_discovery(to_string(d)), d);
  }
  EXPECT_THROW(parse_transport_mode("udp"), TransportError);
  EXPECT_THROW(parse_discovery("multicast"), TransportError);
}

TEST(TransportOptions, DescribeNamesDomainAndMode) {
  TransportOptions o;
  o.domain_id = 7;
  EXPECT_EQ(describe(o), "domain 7, loopback (UDPv4 127.0.0.1, 120 peers)");
  o.discovery = Discovery::kServer;
  EXPECT_EQ(describe(o), "domain 7, loopback (UDPv4 127.0.0.1, client of the discovery server on "
                         "port 9150)");
  EXPECT_EQ(discovery_server_port(7), 7400u + 250u * 7u);
}

TEST(TransportPorts, DomainsInsideTheEphemeralRangeAreWarnedAbout) {
  const swarm::testing::TestDir dir;
  const std::string range = (dir / "ip_local_port_range").string();
  std::ofstream(range) << "32768\t60999\n";
  TransportOptions o;
  o.domain_id = 0;
  EXPECT_EQ(participant_port_span(o).first, 7400u);
  EXPECT_EQ(participant_port_span(o).last, 7400u + 11u + 2u * 119u);
  EXPECT_FALSE(ephemeral_port_warning(o, range));
  o.domain_id = 100;  // 32400 .. 32649
  EXPECT_FALSE(ephemeral_port_warning(o, range));
  o.domain_id = 101;  // 32650 .. 32899: overlaps 32768
  const auto w = ephemeral_port_warning(o, range);
  ASSERT_TRUE(w);
  EXPECT_NE(w->find("DDS domain 101 uses UDP ports 32650-32899"), std::string::npos) << *w;
  EXPECT_NE(w->find("32768-60999"), std::string::npos) << *w;
  o.domain_id = 179;
  EXPECT_TRUE(ephemeral_port_warning(o, range));
  o.domain_id = 215;  // 61150 ..
  EXPECT_FALSE(ephemeral_port_warning(o, range));
  o.domain_id = 101;
  o.max_participants_per_host = 10;  // 32650 .. 32679: clear
  EXPECT_FALSE(ephemeral_port_warning(o, range));
  EXPECT_FALSE(ephemeral_port_warning(o, range + ".missing"));  // unreadable: no warning
  std::ofstream(range) << "garbage\n";
  o.domain_id = 179;
  EXPECT_FALSE(ephemeral_port_warning(o, range));
  std::filesystem::remove(range);
}

}  // namespace
}  // namespace swarm::middleware
