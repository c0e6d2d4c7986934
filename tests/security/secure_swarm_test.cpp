// Secure mode with real processes (docs/security.md). One secure `swarm run paper_fig5`
// (sim + 3 agents over DDS Security, loopback, its own domain) flown while
//   * a stranger (a plain participant of this test, no certificates) writes TickInfo(finished)
//     and READY for every id: it must match nothing and receive nothing;
//   * an impostor holding UAV 2's certificate tries to write as UAV 3: its writers outside
//     its partition and readers of UAV 3's state are refused by its own access control, and
//     what it writes as UAV 3 from its legal writers is refused by every reader (counted);
// and the run still equals the in-process run byte for byte. Then bad key material stops
// swarm-sim, swarm-agent and swarm run with exit 2 and a message naming the file.
#include <sys/stat.h>

#include <atomic>
#include <fstream>
#include <thread>

#include "idl/swarm_msgsPubSubTypes.h"
#include "middleware/dds_node.hpp"
#include "middleware/security.hpp"
#include "tests/integration/swarm_test_support.hpp"
#include "tests/support/wait.hpp"
#include "tools/swarm/keys.hpp"

namespace swarm::testing {
namespace {

namespace fs = std::filesystem;
namespace mw = swarm::middleware;
namespace msgs = swarm::msgs;
namespace fdds = eprosima::fastdds::dds;

constexpr int kSecureDomainOffset = 23;  // the offset table: tests/integration/CMakeLists.txt
constexpr int kBadInputDomainOffset = 20;  // like process_negatives: nothing joins a domain

mw::TransportOptions transport(int domain, const fs::path& keys = {}, const std::string& identity = {}) {
  mw::TransportOptions t;
  t.domain_id = static_cast<std::uint32_t>(domain);
  t.security = mw::SecurityOptions{.keys_dir = keys.string(), .identity = identity};
  return t;
}

mw::QosSizing run_sizing(int n) {
  mw::QosSizing s{n, mw::RunMode::kLockstep, 8};
  s.liveliness_lease_s = mw::liveliness_lease_for(n);
  return s;
}

// A participant without certificates: reads sim topics, writes a finishing TickInfo and READY.
struct Stranger {
  explicit Stranger(int domain) : node("swarm-test-stranger", transport(domain)) {
    const mw::QosSizing sizing = run_sizing(3);
    scenario.on_sample = [this](const msgs::ScenarioInfo&, const fdds::SampleInfo&) { ++received; };
    ticks.on_sample = [this](const msgs::TickInfo&, const fdds::SampleInfo&) { ++received; };
    scenario_reader = node.make_reader(mw::TopicId::kScenarioInfo, mw::QosSizing{1, mw::RunMode::kLockstep, 8}, &scenario);
    tick_reader = node.make_reader(mw::TopicId::kTickInfo, sizing, &ticks);
    tick_writer = node.make_writer(mw::TopicId::kTickInfo, sizing);
    status_writer = node.make_writer(mw::TopicId::kAgentStatus, sizing);
  }
  void attack() {
    msgs::TickInfo t;
    t.tick(1'000'000'000'000LL);
    t.finished(true);
    tick_writer->write(&t);
    for (int id = 1; id <= 3; ++id) {
      msgs::AgentStatus st;
      st.uav_id(id);
      st.state(msgs::AGENT_READY);
      status_writer->write(&st);
    }
  }
  int matched() const {
    fdds::PublicationMatchedStatus p;
    fdds::SubscriptionMatchedStatus s1, s2;
    tick_writer->get_publication_matched_status(p);
    tick_reader->get_subscription_matched_status(s1);
    scenario_reader->get_subscription_matched_status(s2);
    return p.total_count + s1.total_count + s2.total_count;
  }
  mw::SampleListener<msgs::ScenarioInfo> scenario;
  mw::SampleListener<msgs::TickInfo> ticks;
  std::atomic<int> received{0};
  mw::DdsNode node;
  fdds::DataReader* scenario_reader = nullptr;
  fdds::DataReader* tick_reader = nullptr;
  fdds::DataWriter* tick_writer = nullptr;
  fdds::DataWriter* status_writer = nullptr;
};

// A participant with UAV 2's certificate that speaks for UAV 3.
struct Impostor {
  Impostor(int domain, const fs::path& keys) : node("swarm-test-impostor", transport(domain, keys, "uav-2")) {
    const mw::QosSizing sizing = run_sizing(3);
    scenario.on_sample = [this](const msgs::ScenarioInfo& s, const fdds::SampleInfo&) { run_id = s.run_id(); };
    ticks.on_sample = [this](const msgs::TickInfo& t, const fdds::SampleInfo&) { tick = t.tick(); };
    node.make_reader(mw::TopicId::kScenarioInfo, mw::QosSizing{1, mw::RunMode::kLockstep, 8}, &scenario);
    node.make_reader(mw::TopicId::kTickInfo, sizing, &ticks);
    control = node.make_writer(mw::TopicId::kControl, sizing);
    status = node.make_writer(mw::TopicId::kAgentStatus, sizing);
    rows = node.make_writer(mw::TopicId::kTargetDistances, sizing);
  }
  void attack() {
    msgs::Control c;
    c.uav_id(3);
    c.run_id(run_id.load());
    c.tick(tick.load());
    c.u1(50.0);
    control->write(&c);
    msgs::AgentStatus st;
    st.uav_id(3);
    st.run_id(run_id.load());
    st.state(msgs::AGENT_LEAVING);
    status->write(&st);
    msgs::TargetDistances r;
    r.uav_id(3);
    r.run_id(run_id.load());
    r.tick(tick.load());
    r.distances({0.0, 0.0});
    rows->write(&r);
    ++written;
  }
  mw::SampleListener<msgs::ScenarioInfo> scenario;
  mw::SampleListener<msgs::TickInfo> ticks;
  std::atomic<std::uint64_t> run_id{0};
  std::atomic<std::int64_t> tick{0};
  std::atomic<int> written{0};
  mw::DdsNode node;
  fdds::DataWriter* control = nullptr;
  fdds::DataWriter* status = nullptr;
  fdds::DataWriter* rows = nullptr;
};

unsigned mode_of(const fs::path& p) {
  struct stat st{};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 0777;
}

long refused_in(const fs::path& log) {
  const std::string text = read_file(log);
  const std::string key = "secure mode: ";
  const auto at = text.rfind(key);
  return at == std::string::npos ? -1 : std::stol(text.substr(at + key.size()));
}

TEST(SecureSwarm, Fig5EqualsInProcessWhileStrangerAndImpostorFail) {
  const int domain = test_domain(kSecureDomainOffset);
  const fs::path dir = test_dir("secure_fig5");
  fs::remove_all(dir);
  cli::make_run_keys(dir / "keys", {1, 2, 3}, cli::KeyOptions{});

  Stranger stranger(domain);
  Impostor impostor(domain, dir / "keys");
  const mw::QosSizing sizing = run_sizing(3);
  // Its own access control refuses what uav-2's permissions do not grant.
  EXPECT_THROW(impostor.node.make_partitioned_writer(mw::TopicId::kControl, sizing, {mw::identity_partition(3)}),
               std::runtime_error);
  EXPECT_THROW(impostor.node.make_writer(mw::TopicId::kTickInfo, sizing), std::runtime_error);
  mw::SampleListener<msgs::UavState> state3;
  EXPECT_THROW(impostor.node.make_reader(mw::TopicId::kUavState, sizing, &state3,
                                         mw::get_uav_state_topic(impostor.node.participant(), 3, sizing)),
               std::runtime_error);

  const fs::path out = dir / "out";
  ChildProcess run({(bin_dir() / "swarm").string(), "run", "paper_fig5", "--secure", "--keys",
                    (dir / "keys").string(), "--domain", std::to_string(domain), "--out", out.string(),
                    "--no-replay", "--quiet"},
                   dir / "swarm_run.log");
  std::optional<int> rc;
  const auto deadline = std::chrono::steady_clock::now() + 300s;
  while (!(rc = run.wait_for(20ms)) && std::chrono::steady_clock::now() < deadline) {
    stranger.attack();
    if (impostor.run_id.load() != 0) impostor.attack();
  }
  ASSERT_TRUE(rc.has_value()) << "swarm run did not finish";
  ASSERT_EQ(*rc, 0) << read_file(dir / "swarm_run.log") << read_file(out / "logs" / "sim.log");

  const fs::path ref_dir = dir / "in_process";
  run_in_process_reference("paper_fig5", {}, ref_dir);
  EXPECT_TRUE(files_identical(ref_dir / "trajectory.csv", out / "trajectory.csv"));

  EXPECT_EQ(stranger.received.load(), 0);
  EXPECT_EQ(stranger.matched(), 0);
  EXPECT_GT(impostor.written.load(), 10);
  const nlohmann::json summary = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(summary["security"]["identity"], "sim");
  EXPECT_GT(summary["security"]["identity_refused"].get<long>(), 0) << summary["security"];
  EXPECT_EQ(summary["distributed"]["losses"].size(), 0u);
  for (int id : {1, 2, 3}) {  // every agent reads rows (and statuses): each refused UAV 3's
    EXPECT_GT(refused_in(out / "logs" / ("agent_" + std::to_string(id) + ".log")), 0) << "agent " << id;
  }
}

TEST(SecureSwarm, RunKeysArePrivate) {
  const fs::path dir = test_dir("secure_run_keys");
  fs::remove_all(dir);
  cli::make_run_keys(dir / "keys", {1, 2}, cli::KeyOptions{});
  EXPECT_EQ(mode_of(dir / "keys"), 0700u);
  for (const char* f : {"ca.key.pem", "sim.key.pem", "uav-1.key.pem", "uav-2.key.pem"}) {
    EXPECT_EQ(mode_of(dir / "keys" / f), 0600u) << f;
  }
  fs::remove_all(dir);
}

struct BadKeysCase {
  std::string what;
  std::vector<std::string> argv_tail;  // after the binary
  std::string binary;
  std::string needle;  // in the log
};

// swarm-sim / swarm-agent / swarm run with broken key material: exit 2, the file named.
TEST(SecureSwarm, BadKeyMaterialStopsTheProcessWithExit2) {
  const int domain = test_domain(kBadInputDomainOffset);
  const fs::path dir = test_dir("secure_bad_keys");
  fs::remove_all(dir);
  const fs::path keys = dir / "keys";
  cli::make_run_keys(keys, {1, 2}, cli::KeyOptions{});
  cli::make_run_keys(dir / "foreign", {1}, cli::KeyOptions{});
  cli::KeyOptions expired;
  expired.days = 1;
  expired.valid_from_s = -3 * 86400L;
  cli::issue_key(keys, "uav-1", expired);                                      // expired
  std::ofstream(keys / "uav-2.cert.pem") << "-----BEGIN CERTIFICATE-----\nbad\n";  // bad
  fs::copy_file(dir / "foreign" / "sim.cert.pem", keys / "sim.cert.pem",         // foreign
                fs::copy_options::overwrite_existing);
  fs::copy_file(dir / "foreign" / "sim.key.pem", keys / "sim.key.pem", fs::copy_options::overwrite_existing);
  const std::string d = std::to_string(domain);
  const std::vector<BadKeysCase> cases = {
      {"expired", {"--id", "1", "--keys", keys.string(), "--domain", d}, "swarm-agent",
       (keys / "uav-1.cert.pem").string() + ": certificate has expired"},
      {"bad", {"--id", "2", "--keys", keys.string(), "--domain", d}, "swarm-agent",
       (keys / "uav-2.cert.pem").string() + ": not a PEM certificate"},
      {"foreign", {"paper_fig5", "--keys", keys.string(), "--domain", d, "--out", (dir / "sim_out").string()},
       "swarm-sim", (keys / "sim.cert.pem").string() + ": unable to get local issuer certificate: not signed by the CA"},
      {"missing", {"run", "paper_fig5", "--keys", (dir / "foreign").string(), "--domain", d, "--out",
                   (dir / "run_out").string()},
       "swarm", (dir / "foreign" / "uav-2.cert.pem").string() + ": missing"},
  };
  for (const BadKeysCase& c : cases) {
    std::vector<std::string> argv = {(bin_dir() / c.binary).string()};
    argv.insert(argv.end(), c.argv_tail.begin(), c.argv_tail.end());
    ChildProcess p(argv, dir / (c.what + ".log"));
    const auto rc = p.wait_for(30s);
    ASSERT_TRUE(rc.has_value()) << c.what;
    EXPECT_EQ(*rc, 2) << c.what << ": " << read_file(dir / (c.what + ".log"));
    EXPECT_NE(read_file(dir / (c.what + ".log")).find(c.needle), std::string::npos)
        << c.what << ": " << read_file(dir / (c.what + ".log"));
  }
  EXPECT_FALSE(fs::exists(dir / "run_out" / "logs")) << "swarm run started processes";
  EXPECT_FALSE(fs::exists(dir / "sim_out" / "summary.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace swarm::testing
