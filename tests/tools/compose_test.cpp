// `swarm compose`: the generated Docker Compose file, parsed back with yaml-cpp. For every
// N = 1..60 it holds the sim and N agent services, each on the internal network with a
// unique address in the subnet, each process whitelisted to its own address with every
// other container as a unicast peer; every container is hardened (cap_drop ALL,
// no-new-privileges, read-only root, tmpfs /tmp; /out the only writable mount); every '$' is
// written "$$" (Compose substitutes nothing); a scenario name that is not safe for the default
// out/<name> needs --out, and a writable bind outside the output folder is refused; bad
// options are refused naming them. The command itself: compose_command_test.cpp.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <arpa/inet.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/scenario.hpp"
#include "middleware/run_id.hpp"
#include "tests/support/test_dir.hpp"
#include "tools/swarm/compose.hpp"

namespace swarm::cli {
namespace {
namespace fs = std::filesystem;

/// A valid scenario with `n` UAVs (ids 10, 20, ... so ids and addresses differ) and 2 targets.
std::string scenario_text(int n) {
  std::ostringstream s;
  s << "name: swarm_n" << n << "\nparams: {dt: 0.01, t_end: 1}\nuavs:\n";
  for (int i = 0; i < n; ++i) {
    s << "  - {id: " << 10 * (i + 1) << ", x: " << 5 * i << ", y: 0, z: 20}\n";
  }
  s << "targets:\n  - {id: 1, x: 40, y: 0}\n  - {id: 2, x: -40, y: 0}\n";
  return s.str();
}

std::uint32_t ip(const std::string& s) {
  in_addr a{};
  EXPECT_EQ(inet_pton(AF_INET, s.c_str(), &a), 1) << s;
  return ntohl(a.s_addr);
}

std::vector<std::string> command_of(const YAML::Node& service) {
  std::vector<std::string> argv;
  for (const auto& a : service["command"]) argv.push_back(a.as<std::string>());
  return argv;
}

/// Values of every occurrence of `flag` in argv.
std::vector<std::string> values(const std::vector<std::string>& argv, const std::string& flag) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i + 1 < argv.size(); ++i) {
    if (argv[i] == flag) out.push_back(argv[i + 1]);
  }
  return out;
}

YAML::Node generate(const Scenario& scenario, const ComposeOptions& o, const std::string& file = "") {
  const std::string text = render_compose(plan_compose(scenario, o, file), o);
  return YAML::Load(text);
}

TEST(Compose, EveryNFrom1To60GivesOneServicePerUavOnAnInternalNetwork) {
  ComposeOptions o;
  o.out_dir = "/tmp/compose_test_out";
  o.domain = 7;
  for (int n = 1; n <= 60; ++n) {
    SCOPED_TRACE("N = " + std::to_string(n));
    const Scenario sc = parse_scenario(scenario_text(n), "gen.yaml");
    const YAML::Node doc = generate(sc, o);
    EXPECT_FALSE(doc["version"]) << "no version key: the Compose Specification";
    const YAML::Node services = doc["services"];
    ASSERT_TRUE(services.IsMap());
    ASSERT_EQ(services.size(), static_cast<std::size_t>(n) + 1);

    // The network: internal, with the subnet and gateway.
    const YAML::Node net = doc["networks"]["swarm"];
    ASSERT_TRUE(net.IsMap());
    EXPECT_TRUE(net["internal"].as<bool>());
    EXPECT_FALSE(net["external"]);
    EXPECT_EQ(net["driver"].as<std::string>(), "bridge");
    ASSERT_EQ(net["ipam"]["config"].size(), 1u);
    EXPECT_EQ(net["ipam"]["config"][0]["subnet"].as<std::string>(), "10.210.0.0/24");
    EXPECT_EQ(net["ipam"]["config"][0]["gateway"].as<std::string>(), "10.210.0.1");

    std::map<std::string, std::string> address_of;  // service -> address
    std::set<std::string> addresses;
    for (const auto& kv : services) {
      const std::string name = kv.first.as<std::string>();
      const YAML::Node svc = kv.second;
      EXPECT_EQ(svc["image"].as<std::string>(), "dds-swarm:latest") << name;
      EXPECT_TRUE(svc["init"].as<bool>()) << name;
      ASSERT_EQ(svc["networks"].size(), 1u) << name;
      const std::string a = svc["networks"]["swarm"]["ipv4_address"].as<std::string>();
      EXPECT_EQ(ip(a) & 0xffffff00u, ip("10.210.0.0")) << name << " " << a << " outside the subnet";
      EXPECT_NE(a, "10.210.0.1") << name << " has the gateway's address";
      EXPECT_NE(a, "10.210.0.255") << name << " has the broadcast address";
      EXPECT_TRUE(addresses.insert(a).second) << name << ": address " << a << " used twice";
      address_of[name] = a;
    }
    ASSERT_TRUE(address_of.count("sim"));
    for (const UavSpec& u : sc.uavs) {
      EXPECT_TRUE(address_of.count("uav-" + std::to_string(u.id))) << "no service for UAV " << u.id;
    }

    // Every process: its own interface, every other container as a peer, one participant,
    // the domain.
    for (const auto& kv : services) {
      const std::string name = kv.first.as<std::string>();
      const auto argv = command_of(kv.second);
      ASSERT_FALSE(argv.empty());
      EXPECT_EQ(values(argv, "--dds-interface"), std::vector<std::string>{address_of[name]}) << name;
      const auto peers = values(argv, "--dds-peer");
      std::set<std::string> want(addresses);
      want.erase(address_of[name]);
      EXPECT_EQ(std::set<std::string>(peers.begin(), peers.end()), want) << name;
      EXPECT_EQ(peers.size(), static_cast<std::size_t>(n)) << name << ": a peer listed twice";
      EXPECT_EQ(values(argv, "--dds-max-participants"), std::vector<std::string>{"1"}) << name;
      EXPECT_EQ(values(argv, "--domain"), std::vector<std::string>{"7"}) << name;
      EXPECT_TRUE(values(argv, "--dds-profile").empty()) << name;
      if (name == "sim") {
        EXPECT_EQ(argv[0], "swarm-sim");
        EXPECT_EQ(argv[1], "swarm_n" + std::to_string(n));
        EXPECT_EQ(values(argv, "--out"), std::vector<std::string>{"/out"});
        EXPECT_EQ(values(argv, "--mode"), std::vector<std::string>{"lockstep"});
      } else {
        EXPECT_EQ(argv[0], "swarm-agent");
        EXPECT_EQ("uav-" + values(argv, "--id").at(0), name);
        EXPECT_FALSE(kv.second["volumes"]) << name << ": agents write nothing";
      }
    }
    // Outputs: the sim's /out is a bind mount of the (absolute) output folder.
    const YAML::Node vols = services["sim"]["volumes"];
    ASSERT_EQ(vols.size(), 1u);
    EXPECT_EQ(vols[0]["type"].as<std::string>(), "bind");
    EXPECT_EQ(vols[0]["source"].as<std::string>(), "/tmp/compose_test_out");
    EXPECT_EQ(vols[0]["target"].as<std::string>(), "/out");
  }
}

TEST(Compose, OptionsReachTheServices) {
  const Scenario sc = load_scenario("paper_fig5");
  ComposeOptions o;
  o.out_dir = "relative/out";
  o.image = "registry.example/dds-swarm:1.2";
  o.subnet = "192.168.77.0/28";
  o.mode = "realtime";
  o.every = 10;
  o.join_timeout_s = 45;
  o.user = "1234:5678";
  o.sets = {"kappa=3", "t_end=5"};
  const YAML::Node doc = generate(sc, o);
  const YAML::Node sim = doc["services"]["sim"];
  EXPECT_EQ(sim["image"].as<std::string>(), o.image);
  EXPECT_EQ(sim["user"].as<std::string>(), "1234:5678");
  EXPECT_FALSE(doc["services"]["uav-1"]["user"]) << "agents run as the image's user";
  const auto argv = command_of(sim);
  EXPECT_EQ(values(argv, "--set"), (std::vector<std::string>{"kappa=3", "t_end=5"}));
  EXPECT_EQ(values(argv, "--mode"), std::vector<std::string>{"realtime"});
  EXPECT_EQ(values(argv, "--every"), std::vector<std::string>{"10"});
  EXPECT_EQ(values(argv, "--join-timeout"), std::vector<std::string>{"45"});
  EXPECT_TRUE(values(argv, "--max-rate").empty());
  o.mode = "lockstep";
  o.max_rate = 250;
  EXPECT_EQ(values(command_of(generate(sc, o)["services"]["sim"]), "--max-rate"), std::vector<std::string>{"250"});
  o.mode = "realtime";
  EXPECT_THROW(plan_compose(sc, o, ""), ComposeError);
  o.max_rate = 0;
  EXPECT_EQ(values(command_of(doc["services"]["uav-2"]), "--join-timeout"),
            std::vector<std::string>{"45"});
  EXPECT_EQ(sim["networks"]["swarm"]["ipv4_address"].as<std::string>(), "192.168.77.2");
  EXPECT_EQ(doc["services"]["uav-3"]["networks"]["swarm"]["ipv4_address"].as<std::string>(),
            "192.168.77.5");
  EXPECT_EQ(sim["volumes"][0]["source"].as<std::string>(),
            (fs::current_path() / "relative/out").lexically_normal().string());
  // Deterministic given the run id: the same input gives the same bytes.
  o.run_id = "5eed";
  EXPECT_EQ(render_compose(plan_compose(sc, o, ""), o), render_compose(plan_compose(sc, o, ""), o));
}

// The sim and every agent get one --run-id: the agents then take the sim's topics of that run
// only, from the sim that announces it (docs/trust.md), in compose and stack files alike, a
// restarted task too. A fresh one per generated file unless --run-id is given.
TEST(Compose, EveryServiceGetsTheSameRunId) {
  const Scenario sc = parse_scenario(scenario_text(4), "gen.yaml");
  for (const bool stack : {false, true}) {
    SCOPED_TRACE(stack ? "stack" : "compose");
    ComposeOptions o;
    o.out_dir = "/tmp/compose_test_out";
    o.stack = stack;
    const ComposePlan plan = plan_compose(sc, o, "");
    ASSERT_TRUE(swarm::middleware::parse_run_id(plan.run_id).has_value()) << plan.run_id;
    const YAML::Node doc = YAML::Load(render_compose(plan, o));
    ASSERT_EQ(doc["services"].size(), 5u);
    for (const auto& kv : doc["services"]) {
      EXPECT_EQ(values(command_of(kv.second), "--run-id"), std::vector<std::string>{plan.run_id})
          << kv.first.as<std::string>();
    }
    EXPECT_NE(plan_compose(sc, o, "").run_id, plan.run_id) << "a fresh one per file";
    o.run_id = "C0FFEE";
    for (const auto& kv : generate(sc, o)["services"]) {
      EXPECT_EQ(values(command_of(kv.second), "--run-id"), std::vector<std::string>{"C0FFEE"})
          << kv.first.as<std::string>();
    }
  }
}

TEST(Compose, ScenarioFileIsMountedReadOnlyIntoTheSim) {
  const swarm::testing::TestDir dir;  // <build tree>/test-tmp/<test>, removed afterwards
  const fs::path file = dir / "my scenario.yaml";
  std::ofstream(file) << scenario_text(4);
  const Scenario sc = load_scenario(file.string());
  ComposeOptions o;
  const YAML::Node doc = generate(sc, o, file.string());
  const YAML::Node sim = doc["services"]["sim"];
  EXPECT_EQ(command_of(sim)[1], "/scenario/my scenario.yaml");
  ASSERT_EQ(sim["volumes"].size(), 2u);
  EXPECT_EQ(sim["volumes"][1]["source"].as<std::string>(), file.string());
  EXPECT_EQ(sim["volumes"][1]["target"].as<std::string>(), "/scenario/my scenario.yaml");
  EXPECT_TRUE(sim["volumes"][1]["read_only"].as<bool>());
  // Default output folder: out/<scenario name>, absolute.
  EXPECT_EQ(sim["volumes"][0]["source"].as<std::string>(), (fs::current_path() / "out/swarm_n4").string());
}

TEST(Compose, ExternalNetworkOnlyWhenAskedAndNeverInternalThen) {
  const Scenario sc = load_scenario("paper_fig5");
  ComposeOptions o;
  o.external_network = "lab_macvlan";
  o.subnet = "10.20.30.0/24";
  const YAML::Node net = generate(sc, o)["networks"]["swarm"];
  EXPECT_TRUE(net["external"].as<bool>());
  EXPECT_EQ(net["name"].as<std::string>(), "lab_macvlan");
  EXPECT_FALSE(net["internal"]);
  EXPECT_FALSE(net["ipam"]);
}

TEST(Compose, BadOptionsAreRefusedNamingTheOption) {
  const Scenario sc = parse_scenario(scenario_text(6), "gen.yaml");
  auto error_of = [&](ComposeOptions o) -> std::string {
    try {
      plan_compose(sc, o, "");
    } catch (const ComposeError& e) {
      return e.what();
    }
    return "(no error)";
  };
  auto with = [](auto change) {
    ComposeOptions o;
    change(o);
    return o;
  };
  EXPECT_NE(error_of(with([](auto& o) { o.subnet = "10.210.0.0"; })).find("CIDR"), std::string::npos);
  for (const char* bad : {"0", "xyz", "12345678901234567", "1 2"}) {
    EXPECT_NE(error_of(with([&](auto& o) { o.run_id = bad; })).find("--run-id '" + std::string(bad) + "'"),
              std::string::npos) << bad;
  }
  EXPECT_NE(error_of(with([](auto& o) { o.subnet = "10.210.0.300/24"; })).find("--subnet"), std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.subnet = "10.210.0.0/24x"; })).find("--subnet"), std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.subnet = "10.210.0.5/24"; })).find("did you mean 10.210.0.0/24"),
            std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.subnet = "10.0.0.0/30"; })).find("out of range 8..29"),
            std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.subnet = "127.0.0.0/24"; })).find("not a unicast"),
            std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.subnet = "239.1.0.0/24"; })).find("not a unicast"),
            std::string::npos);
  // /29: 6 host addresses; gateway + sim + 6 agents need 8.
  EXPECT_NE(error_of(with([](auto& o) { o.subnet = "10.1.2.8/29"; })).find("need 8"), std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.domain = 232; })).find("--domain"), std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.mode = "fast"; })).find("--mode"), std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.every = 0; })).find("--every"), std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.image = "a b"; })).find("--image"), std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.image = ""; })).find("--image"), std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.user = "root"; })).find("--user"), std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.external_network = "-x"; })).find("--external-network"),
            std::string::npos);
  EXPECT_NE(error_of(with([](auto& o) { o.out_dir = "/"; })).find("--out"), std::string::npos);
  // 252 agents fit a /24 exactly (gateway .1, sim .2, agents .3 .. .254).
  const Scenario big = parse_scenario(scenario_text(252), "big.yaml");
  EXPECT_NO_THROW(plan_compose(big, ComposeOptions{}, ""));
  const Scenario too_big = parse_scenario(scenario_text(253), "too_big.yaml");
  EXPECT_THROW(plan_compose(too_big, ComposeOptions{}, ""), ComposeError);
}

// ---- hardening, '$' escaping, bind mounts (issue 13) --------------------------------------

std::vector<std::string> strings_of(const YAML::Node& seq) {
  std::vector<std::string> v;
  for (const auto& e : seq) v.push_back(e.as<std::string>());
  return v;
}

TEST(ComposeHardening, EveryServiceDropsAllCapabilitiesGainsNoPrivilegesAndHasAReadOnlyRoot) {
  ComposeOptions o;
  o.out_dir = "/tmp/compose_test_out";
  for (int n : {1, 3, 17}) {
    SCOPED_TRACE("N = " + std::to_string(n));
    const YAML::Node doc = generate(parse_scenario(scenario_text(n), "gen.yaml"), o);
    ASSERT_EQ(doc["services"].size(), static_cast<std::size_t>(n) + 1);
    for (const auto& kv : doc["services"]) {
      const std::string name = kv.first.as<std::string>();
      const YAML::Node svc = kv.second;
      EXPECT_EQ(strings_of(svc["cap_drop"]), std::vector<std::string>{"ALL"}) << name;
      EXPECT_FALSE(svc["cap_add"]) << name;
      EXPECT_FALSE(svc["privileged"]) << name;
      EXPECT_EQ(strings_of(svc["security_opt"]), std::vector<std::string>{"no-new-privileges:true"}) << name;
      EXPECT_TRUE(svc["read_only"].as<bool>()) << name;
      const auto tmpfs = strings_of(svc["tmpfs"]);
      ASSERT_EQ(tmpfs.size(), 1u) << name;
      EXPECT_EQ(tmpfs[0].rfind("/tmp:", 0), 0u) << name << ": " << tmpfs[0];
      EXPECT_NE(tmpfs[0].find("noexec"), std::string::npos) << tmpfs[0];
      EXPECT_NE(tmpfs[0].find("size="), std::string::npos) << tmpfs[0];
      // The only writable mount: the sim's /out.
      if (name == "sim") {
        ASSERT_EQ(svc["volumes"].size(), 1u);
        EXPECT_EQ(svc["volumes"][0]["target"].as<std::string>(), "/out");
        EXPECT_FALSE(svc["volumes"][0]["read_only"]);
      } else {
        EXPECT_FALSE(svc["volumes"]) << name;
      }
    }
    EXPECT_TRUE(doc["networks"]["swarm"]["internal"].as<bool>());
  }
}

/// What Compose makes of a value: "$$" is one literal '$' (a lone '$' would start a variable).
std::string compose_value(const std::string& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] == '$') {
      EXPECT_TRUE(i + 1 < v.size() && v[i + 1] == '$') << "a lone '$' in " << v;
      ++i;
    }
    out += v[i];
  }
  return out;
}

/// Every scalar of the document (keys and values) in document order.
void scalars(const YAML::Node& n, std::vector<std::string>& out) {
  if (n.IsScalar()) {
    out.push_back(n.Scalar());
  } else if (n.IsSequence()) {
    for (const auto& e : n) scalars(e, out);
  } else if (n.IsMap()) {
    for (const auto& kv : n) {
      scalars(kv.first, out);
      scalars(kv.second, out);
    }
  }
}

// --- stack mode (docker stack deploy) -----------------------------------------------------------

ComposeOptions stack_options() {
  ComposeOptions o;
  o.stack = true;
  o.out_dir = "/tmp/compose_test_out";
  o.domain = 7;
  o.subnet = "10.220.0.0/24";
  return o;
}

TEST(ComposeStack, EveryNGivesOneServicePerUavPeeredByNameOnAnInternalOverlay) {
  const ComposeOptions o = stack_options();
  for (int n : {1, 3, 17, 60}) {
    SCOPED_TRACE("N = " + std::to_string(n));
    const Scenario sc = parse_scenario(scenario_text(n), "gen.yaml");
    const YAML::Node doc = generate(sc, o);
    EXPECT_EQ(doc["version"].as<std::string>(), "3.8") << "docker stack deploy (20.10) needs it";
    const YAML::Node net = doc["networks"]["swarm"];
    EXPECT_EQ(net["driver"].as<std::string>(), "overlay");
    EXPECT_TRUE(net["attachable"].as<bool>());
    EXPECT_TRUE(net["internal"].as<bool>());
    EXPECT_TRUE(net["driver_opts"]["encrypted"].IsDefined());
    EXPECT_EQ(net["ipam"]["config"][0]["subnet"].as<std::string>(), "10.220.0.0/24");
    const YAML::Node services = doc["services"];
    ASSERT_EQ(services.size(), static_cast<std::size_t>(n) + 1);
    std::set<std::string> names;
    for (const auto& kv : services) names.insert(kv.first.as<std::string>());
    for (const auto& kv : services) {
      const std::string name = kv.first.as<std::string>();
      const YAML::Node svc = kv.second;
      EXPECT_FALSE(svc["ports"]) << name << ": nothing published";
      EXPECT_FALSE(svc["network_mode"]) << name;
      ASSERT_TRUE(svc["networks"].IsSequence()) << name;
      EXPECT_EQ(svc["networks"].size(), 1u) << name;
      EXPECT_EQ(svc["networks"][0].as<std::string>(), "swarm") << name;
      const YAML::Node deploy = svc["deploy"];
      EXPECT_EQ(deploy["replicas"].as<int>(), 1) << name;
      EXPECT_EQ(deploy["endpoint_mode"].as<std::string>(), "dnsrr") << name;
      const auto argv = command_of(svc);
      EXPECT_EQ(values(argv, "--dds-interface"), std::vector<std::string>{"10.220.0.0/24"}) << name;
      const auto peers = values(argv, "--dds-peer");
      std::set<std::string> want(names);
      want.erase(name);
      EXPECT_EQ(std::set<std::string>(peers.begin(), peers.end()), want) << name;
      EXPECT_EQ(peers.size(), static_cast<std::size_t>(n)) << name;
      EXPECT_EQ(values(argv, "--dds-max-participants"), std::vector<std::string>{"1"}) << name;
      EXPECT_EQ(values(argv, "--domain"), std::vector<std::string>{"7"}) << name;
      // Hardening that stack deploy honours; /tmp a 16 MiB tmpfs mount.
      EXPECT_EQ(svc["cap_drop"][0].as<std::string>(), "ALL") << name;
      EXPECT_TRUE(svc["read_only"].as<bool>()) << name;
      EXPECT_FALSE(svc["tmpfs"]) << name << ": ignored by stack deploy; a tmpfs mount instead";
      EXPECT_FALSE(svc["security_opt"]) << name << ": ignored by stack deploy 20.10";
      const YAML::Node vols = svc["volumes"];
      ASSERT_GE(vols.size(), 1u) << name;
      EXPECT_EQ(vols[0]["type"].as<std::string>(), "tmpfs") << name;
      EXPECT_EQ(vols[0]["target"].as<std::string>(), "/tmp") << name;
      EXPECT_EQ(vols[0]["tmpfs"]["size"].as<std::uint64_t>(), 16u << 20) << name;
      const YAML::Node restart = deploy["restart_policy"];
      if (name == "sim") {
        EXPECT_EQ(restart["condition"].as<std::string>(), "none");
        EXPECT_EQ(deploy["placement"]["constraints"][0].as<std::string>(), "node.role == manager");
        ASSERT_EQ(vols.size(), 2u);
        EXPECT_EQ(vols[1]["type"].as<std::string>(), "bind");
        EXPECT_EQ(vols[1]["source"].as<std::string>(), "/tmp/compose_test_out");
        EXPECT_EQ(vols[1]["target"].as<std::string>(), "/out");
        EXPECT_EQ(argv[0], "swarm-sim");
      } else {
        EXPECT_EQ(restart["condition"].as<std::string>(), "on-failure") << name;
        EXPECT_EQ(restart["max_attempts"].as<int>(), kStackRestartMaxAttempts) << name;
        EXPECT_FALSE(deploy["placement"]) << name << ": no constraint unless asked";
        EXPECT_EQ(vols.size(), 1u) << name << ": agents write nothing";
        EXPECT_EQ(argv[0], "swarm-agent");
        EXPECT_EQ(deploy["labels"]["org.dds-swarm.uav-id"].as<std::string>(), values(argv, "--id").at(0));
      }
    }
  }
}

TEST(ComposeStack, PlacementsEncryptionAndTheSubnet) {
  const Scenario sc = load_scenario("paper_fig5");
  ComposeOptions o = stack_options();
  o.placements = {"sim=node.hostname==host-a", "agents=node.labels.dds-swarm.uavs==true",
                  "uav-3 = node.hostname != host-a", "uav-3=node.labels.zone==b"};
  o.encrypt = false;
  const YAML::Node doc = generate(sc, o);
  const auto constraints = [&doc](const std::string& service) {
    std::vector<std::string> c;
    for (const auto& x : doc["services"][service]["deploy"]["placement"]["constraints"]) c.push_back(x.as<std::string>());
    return c;
  };
  EXPECT_EQ(constraints("sim"), std::vector<std::string>{"node.hostname == host-a"});
  EXPECT_EQ(constraints("uav-1"), std::vector<std::string>{"node.labels.dds-swarm.uavs == true"});
  EXPECT_EQ(constraints("uav-3"), (std::vector<std::string>{"node.labels.dds-swarm.uavs == true",
                                                            "node.hostname != host-a", "node.labels.zone == b"}));
  EXPECT_FALSE(doc["networks"]["swarm"]["driver_opts"]) << "--no-encrypt";
  EXPECT_TRUE(doc["networks"]["swarm"]["internal"].as<bool>());

  // A /24 holds 254 - 2 (gateway, sim) - 8 spare = 244 agents in stack mode.
  o = stack_options();
  EXPECT_NO_THROW(plan_compose(parse_scenario(scenario_text(244), "gen.yaml"), o, ""));
  try {
    plan_compose(parse_scenario(scenario_text(245), "gen.yaml"), o, "");
    FAIL() << "no error";
  } catch (const ComposeError& e) {
    EXPECT_NE(std::string(e.what()).find("spare ones for nodes and restarted tasks"), std::string::npos) << e.what();
  }
  // External network: no overlay of ours, no internal key.
  o.external_network = "my-overlay";
  const YAML::Node ext = generate(sc, o);
  EXPECT_TRUE(ext["networks"]["swarm"]["external"].as<bool>());
  EXPECT_FALSE(ext["networks"]["swarm"]["driver"]);
  o.run_id = "5eed";  // deterministic given the run id
  EXPECT_EQ(render_compose(plan_compose(sc, o, ""), o), render_compose(plan_compose(sc, o, ""), o));
}

TEST(ComposeStack, BadPlacementsAndStackOnlyOptionsAreRefused) {
  const Scenario sc = load_scenario("paper_fig5");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"uav-9=node.hostname==a", "SERVICE sim, agents or uav-<id>"},
      {"node.hostname==a", "SERVICE sim, agents or uav-<id>"},
      {"sim=node.hostname", "not a placement constraint"},
      {"sim=node.hostname==", "not a placement constraint"},
      {"sim===a", "not a placement constraint"},
      {"sim=node.hostname==a b", "not a placement constraint"},
      {"sim=node.hostname==\"a\"", "not a placement constraint"},
      {"sim=node host==a", "not a placement constraint"},
  };
  for (const auto& [placement, why] : bad) {
    ComposeOptions o = stack_options();
    o.placements = {placement};
    try {
      plan_compose(sc, o, "");
      ADD_FAILURE() << placement << " accepted";
    } catch (const ComposeError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + placement + "'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
  ComposeOptions plain;
  plain.out_dir = "/tmp/compose_test_out";
  plain.placements = {"sim=node.role==manager"};
  EXPECT_THROW(plan_compose(sc, plain, ""), ComposeError);
  plain.placements.clear();
  plain.encrypt = false;
  EXPECT_THROW(plan_compose(sc, plain, ""), ComposeError);
}

TEST(ComposeEscaping, EveryDollarIsDoubledSoComposeSubstitutesNothing) {
  const swarm::testing::TestDir test_dir;
  const fs::path dir = test_dir / "compose_dollar_$HOME_${USER}";
  fs::create_directories(dir);
  const fs::path file = dir / "s$PATH ${X:-y}.yaml";
  std::ofstream(file) << scenario_text(2);
  const Scenario sc = load_scenario(file.string());
  ComposeOptions o;
  o.out_dir = (dir / "out$USER$$").string();
  o.image = "reg$ISTRY/img:${TAG}";
  o.sets = {"kappa=3"};
  const std::string text = render_compose(plan_compose(sc, o, file.string()), o);
  const YAML::Node doc = YAML::Load(text);
  std::vector<std::string> all;
  scalars(doc, all);
  std::size_t dollars = 0;
  for (const std::string& v : all) {
    compose_value(v);  // fails on a lone '$'
    dollars += static_cast<std::size_t>(std::count(v.begin(), v.end(), '$'));
  }
  EXPECT_GT(dollars, 0u);
  const YAML::Node sim = doc["services"]["sim"];
  EXPECT_EQ(compose_value(sim["image"].as<std::string>()), o.image);
  EXPECT_EQ(compose_value(doc["services"]["uav-10"]["image"].as<std::string>()), o.image);
  EXPECT_EQ(compose_value(sim["volumes"][0]["source"].as<std::string>()), o.out_dir);
  EXPECT_EQ(compose_value(sim["volumes"][1]["source"].as<std::string>()), file.string());
  EXPECT_EQ(compose_value(sim["volumes"][1]["target"].as<std::string>()), "/scenario/s$PATH ${X:-y}.yaml");
  EXPECT_EQ(compose_value(command_of(sim)[1]), "/scenario/s$PATH ${X:-y}.yaml");
}

TEST(ComposeOutput, AnUnsafeScenarioNameNeedsOut) {
  for (const char* bad : {"x'$(touch PWNED)'y", "..", "../../x", "/abs/dir", ".hidden", "a b"}) {
    SCOPED_TRACE(bad);
    std::string text = scenario_text(2);
    text.replace(0, text.find('\n'), "name: \"" + std::string(bad) + "\"");
    const Scenario sc = parse_scenario(text, "hostile.yaml");
    ASSERT_EQ(sc.name, bad);
    try {
      plan_compose(sc, ComposeOptions{}, "");
      ADD_FAILURE() << "a plan without --out";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.key(), "name");
      EXPECT_EQ(e.file(), "hostile.yaml");
      EXPECT_NE(std::string(e.what()).find("--out"), std::string::npos) << e.what();
    }
    ComposeOptions o;
    o.out_dir = "/tmp/compose_hostile";
    EXPECT_EQ(plan_compose(sc, o, "").out_dir, "/tmp/compose_hostile");
  }
}

TEST(ComposeOutput, AWritableBindOutsideTheOutputFolderIsRefused) {
  const Scenario sc = load_scenario("paper_fig5");
  ComposeOptions o;
  o.out_dir = "/tmp/compose_bind/out";
  ComposePlan plan = plan_compose(sc, o, "");
  EXPECT_NO_THROW(render_compose(plan, o));
  for (const char* elsewhere : {"/etc", "/tmp/compose_bind", "/tmp/compose_bind/outside", "/"}) {
    plan.out_dir = elsewhere;
    EXPECT_THROW(render_compose(plan, o), ComposeError) << elsewhere;
  }
  // Default output folder: <cwd>/out/<name>; anywhere else is refused.
  const ComposeOptions d;
  plan = plan_compose(sc, d, "");
  EXPECT_EQ(plan.out_dir, (fs::current_path() / "out" / "paper_fig5").string());
  EXPECT_NO_THROW(render_compose(plan, d));
  plan.out_dir = (fs::current_path() / "elsewhere").string();
  EXPECT_THROW(render_compose(plan, d), ComposeError);
  // The read-only bind must be a regular file.
  plan = plan_compose(sc, o, "");
  plan.scenario_host_path = "/tmp";
  EXPECT_THROW(render_compose(plan, o), ComposeError);
}

TEST(ComposeOutput, ALinkFromOutToElsewhereIsRefused) {
  const fs::path old = fs::current_path();
  const swarm::testing::TestDir test_dir;
  const fs::path dir = test_dir.path();
  fs::create_directories(dir / "out");
  fs::create_directories(dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", dir / "out" / "paper_fig5");
  fs::current_path(dir);
  EXPECT_THROW(plan_compose(load_scenario("paper_fig5"), ComposeOptions{}, ""), ScenarioError);
  fs::current_path(old);
}

}  // namespace
}  // namespace swarm::cli
