// Faults of a distributed swarm: a SIGKILLed agent (noticed, its target reassigned, the run
// completes, the loss recorded), the same agent restarted (rejoins and resumes control), the
// sim killed (every agent leaves with a clear message), a duplicate id (refused; the first
// keeps flying), agents that never join (the run fails clearly), an agent SIGSTOPped
// briefly (a lease flap, no loss) and for long (lost; the orphan frozen and out of the
// table), a stalled lockstep tick, tick 0's longer wait, and realtime's missed and held
// controls. Every detector is shown to fire, not only to read zero; timing claims are
// asserted at their claimed scale (docs/faults.md) with a stated margin.
// Tests wait on what they observe (a SwarmProbe's ticks and leases, log lines), not on
// fixed sleeps, and runs are paced (--max-rate) where the test must act mid-run.
#include <signal.h>

#include <algorithm>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "middleware/dds_node.hpp"
#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"
#include "sim/plant.hpp"
#include "tests/integration/swarm_probe.hpp"
#include "tests/integration/swarm_test_support.hpp"
#include "tests/support/csv.hpp"

namespace swarm::testing {
namespace {

namespace mw = swarm::middleware;
namespace msgs = swarm::msgs;

// The sim's RunStatus samples, as a participant that joins mid-run sees them; and when its
// first TickInfo arrived (for the record: see docs/protocol.md "Late joiners").
class RunStatusObserver {
 public:
  explicit RunStatusObserver(int domain) {
    tick_listener_.on_sample = [this](const msgs::TickInfo&,
                                      const eprosima::fastdds::dds::SampleInfo&) {
      std::lock_guard lock(m_);
      if (!first_tick_at_) first_tick_at_ = std::chrono::steady_clock::now();
    };
    listener_.on_sample = [this](const msgs::RunStatus& st,
                                 const eprosima::fastdds::dds::SampleInfo&) {
      std::lock_guard lock(m_);
      seen_.push_back(st);
      cv_.notify_all();
    };
    mw::TransportOptions transport;
    transport.domain_id = domain;
    node_ = std::make_unique<mw::DdsNode>("run-status-observer", transport);
    node_->make_reader(mw::TopicId::kRunStatus, mw::QosSizing{1, mw::RunMode::kLockstep, 8},
                       &listener_);
    mw::QosSizing sizing{3, mw::RunMode::kLockstep, 8};
    sizing.liveliness_lease_s = mw::liveliness_lease_for(3);
    node_->make_reader(mw::TopicId::kTickInfo, sizing, &tick_listener_);
  }
  std::optional<std::chrono::steady_clock::time_point> first_tick_at() {
    std::lock_guard lock(m_);
    return first_tick_at_;
  }
  // Waits up to `timeout` for a sample in `phase` with exactly these live UAVs.
  bool wait_for(msgs::RunPhase phase, const std::vector<int>& live,
                std::chrono::milliseconds timeout) {
    std::unique_lock lock(m_);
    return cv_.wait_for(lock, timeout, [&] {
      return std::any_of(seen_.begin(), seen_.end(), [&](const msgs::RunStatus& st) {
        return st.phase() == phase && ids(st) == live;
      });
    });
  }
  static std::vector<int> ids(const msgs::RunStatus& st) {
    std::vector<int> out;
    for (const msgs::LiveUav& live : st.live_uavs()) out.push_back(live.uav_id());
    return out;
  }
  std::string dump() {
    std::lock_guard lock(m_);
    std::string out;
    for (const auto& st : seen_) {
      out += "phase " + std::to_string(static_cast<int>(st.phase())) + " tick " +
             std::to_string(st.tick()) + " live";
      for (int id : ids(st)) out += " " + std::to_string(id);
      out += "\n";
    }
    return out;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<msgs::RunStatus> seen_;
  std::optional<std::chrono::steady_clock::time_point> first_tick_at_;
  mw::SampleListener<msgs::RunStatus> listener_;  // the listeners outlive the node
  mw::SampleListener<msgs::TickInfo> tick_listener_;
  std::unique_ptr<mw::DdsNode> node_;
};

// Margins of the timing claims (docs/faults.md, measured there on the 2-core dev host):
// asserted at kMargin x the claim, loose enough for a loaded 2-core CI host, tight enough
// that a detector off by its own scale (a lease of seconds, a grace of tens of seconds) fails.
constexpr double kMargin = 3.0;
constexpr double kLossDetectedS = 0.8;     // lost 0.65-0.8 s after its last control (L = 0.5 s)
constexpr double kAgentsLeaveS = 1.5;      // every agent gone within L + 2 L after the sim died
constexpr double kRunStatusS = 0.5;        // a mid-run joiner has the RunStatus "at once":
                                           // 0.02-0.09 s alone, 0.69 s in a ctest pass (the
                                           // joiner's own participant start-up and discovery
                                           // included); its first TickInfo took 1.7-4.7 s

double seconds_between(std::chrono::steady_clock::time_point a,
                       std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// trajectory.csv as rows of cells, the header first (tests/support/csv.hpp).
std::vector<std::vector<std::string>> csv_rows(const std::filesystem::path& csv) {
  CsvTable t = read_csv(csv);
  std::vector<std::vector<std::string>> rows{std::move(t.header)};
  for (auto& r : t.rows) rows.push_back(std::move(r));
  return rows;
}

// Rows of trajectory.csv as (t, id) -> assigned target id.
std::map<std::pair<double, int>, int> assignments(const std::filesystem::path& csv) {
  std::map<std::pair<double, int>, int> out;
  const auto rows = csv_rows(csv);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    out[{std::stod(rows[i][0]), std::stoi(rows[i][1])}] = std::stoi(rows[i][14]);
  }
  return out;
}

bool has_event(const nlohmann::json& summary, int uav, const std::string& event) {
  for (const auto& e : summary["events"]) {
    if (e["uav"] == uav && e["event"] == event) return true;
  }
  return false;
}

// A swarm of paper_fig5 on test domain `offset` with a probe that joined before the agents
// (so that it sees every tick), all three agents started.
struct ProbedSwarm {
  ProbedSwarm(const std::string& name, int offset, const std::vector<std::string>& sets,
              const std::vector<std::string>& sim_args)
      : swarm(name, test_domain(offset)) {
    swarm.start_sim("paper_fig5", sets, sim_args);
    probe = std::make_unique<SwarmProbe>(swarm.domain(), 3);
    EXPECT_NE(probe->wait_for_scenario(60s), 0u) << "the probe never got the sim's scenario";
    for (int id : {1, 2, 3}) swarm.start_agent(id);
  }
  std::filesystem::path sim_log() const { return swarm.dir() / "logs" / "sim.log"; }
  LocalSwarm swarm;
  std::unique_ptr<SwarmProbe> probe;
};

TEST(Faults, KilledAgentIsDroppedItsTargetReassignedAndItRejoins) {
  // Paced (400 ticks/s: the 8,001 ticks take >= 20 s): unpaced, the two remaining agents once
  // finished the run 2 s after the loss, before the restarted agent had rejoined.
  ProbedSwarm ps("faults_kill", 6, {}, {"--quiet", "--max-rate", "400"});
  LocalSwarm& swarm = ps.swarm;
  const auto sim_log = ps.sim_log();
  ASSERT_TRUE(wait_for_text(sim_log, "all 3 agents joined", 60s)) << read_file(sim_log);
  // UAV 1 holds target 2 from t ~ 2.4 s on: kill it at t >= 3 s (tick 300).
  ASSERT_TRUE(ps.probe->wait_for_tick(300, 60s)) << "the swarm never reached tick 300";
  swarm.agent(1).send(SIGKILL);
  EXPECT_EQ(swarm.agent(1).wait_for(5s), 128 + SIGKILL);
  ASSERT_TRUE(wait_for_text(sim_log, "agent 1 lost", 10s)) << read_file(sim_log);

  // A participant that joins now, mid-run, learns at once who flies (what a restarted or
  // duplicate agent decides on): the sim's RunStatus without UAV 1.
  const auto observer_start = std::chrono::steady_clock::now();
  RunStatusObserver observer(swarm.domain());
  EXPECT_TRUE(observer.wait_for(msgs::RUN_RUNNING, {2, 3}, 10s)) << observer.dump();
  const double run_status_s = seconds_between(observer_start, std::chrono::steady_clock::now());
  std::cout << "[ measured ] a participant joining mid-run had the RunStatus after "
            << run_status_s << " s\n";
  EXPECT_LT(run_status_s, kMargin * kRunStatusS) << "claimed: at once (README: 0.03-0.09 s)";

  const double restarted_after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - observer_start).count();
  swarm.start_agent(1, "swarm-agent", "_restarted");
  ASSERT_TRUE(wait_for_text(sim_log, "agent 1 rejoined", 30s)) << read_file(sim_log);
  EXPECT_TRUE(observer.wait_for(msgs::RUN_RUNNING, {1, 2, 3}, 10s)) << observer.dump();
  const auto rc = swarm.wait_all(300s);
  ASSERT_EQ(rc, 0) << read_file(sim_log);
  for (int id : {2, 3}) EXPECT_EQ(swarm.agent(id).wait_for(1s), 0);
  EXPECT_EQ(swarm.agent(1).wait_for(1s), 0) << read_file(swarm.agent_log(1, "_restarted"));
  EXPECT_TRUE(observer.wait_for(msgs::RUN_FINISHED, {1, 2, 3}, 5s)) << observer.dump();
  // Not asserted (Fast DDS behaviour, docs/protocol.md "Late joiners"): a TickInfo reader
  // that matched mid-run typically got its first sample only when the sim paused — for the
  // rejoin.
  if (const auto first_tick = observer.first_tick_at()) {
    std::cout << "[ measured ] its first TickInfo came "
              << std::chrono::duration<double>(*first_tick - observer_start).count()
              << " s after it joined (agent 1 restarted " << restarted_after_s << " s after)\n";
  }

  const nlohmann::json s = swarm.summary();
  ASSERT_EQ(s["distributed"]["losses"].size(), 1u) << s["distributed"].dump();
  const auto& loss = s["distributed"]["losses"][0];
  EXPECT_EQ(loss["uav"], 1);
  // Detection: the agent's last control to the sim noticing (lease 0.5 s + 0.3 s confirmation).
  EXPECT_LT(loss["silent_s"].get<double>(), kMargin * kLossDetectedS) << "claimed 0.65-0.8 s";
  std::cout << "[ measured ] loss detected " << loss["silent_s"] << " s after the agent's last control\n";
  EXPECT_TRUE(has_event(s, 1, "lost"));
  EXPECT_TRUE(has_event(s, 1, "rejoined"));
  EXPECT_EQ(s["uavs"][0]["status"], "active");  // it flew again under its new agent
  EXPECT_EQ(s["status"], "completed_with_faults");
  EXPECT_EQ(s["distributed"]["assignment_mismatch_ticks"], 0);

  // The target UAV 1 held just before the loss goes to another UAV at the loss tick itself.
  const auto rows = assignments(swarm.out() / "trajectory.csv");
  const double t_loss = loss["t"].get<double>();
  const double dt = 0.01;
  const int held = rows.at({std::round((t_loss - dt) / dt) * dt, 1});
  ASSERT_NE(held, -1) << "UAV 1 had no target before it was lost";
  int taker = -1;
  for (int id : {2, 3}) {
    if (rows.at({t_loss, id}) == held) taker = id;
  }
  EXPECT_NE(taker, -1) << "target " << held << " not reassigned at t = " << t_loss;
}

TEST(Faults, SimKilledEveryAgentLeavesWithAClearMessage) {
  // Paced so that the kill lands mid-run however fast the host is (8,001 ticks >= 40 s).
  ProbedSwarm ps("faults_sim_killed", 7, {}, {"--quiet", "--max-rate", "200"});
  LocalSwarm& swarm = ps.swarm;
  ASSERT_TRUE(ps.probe->wait_for_tick(100, 60s)) << read_file(ps.sim_log());
  swarm.sim().send(SIGKILL);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(swarm.sim().wait_for(5s), 128 + SIGKILL);
  // One deadline for all three (not one each): claimed L + 2 L = 1.5 s.
  const auto deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(kMargin * kAgentsLeaveS));
  for (int id : {1, 2, 3}) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    const auto rc = swarm.agent(id).wait_for(std::max(left, 0ms));
    ASSERT_TRUE(rc.has_value()) << "agent " << id << " still running " << kMargin * kAgentsLeaveS
                                << " s after the sim died (claimed " << kAgentsLeaveS << " s)\n"
                                << read_file(swarm.agent_log(id));
    EXPECT_EQ(*rc, 1);
    EXPECT_NE(read_file(swarm.agent_log(id)).find("lost the sim"), std::string::npos)
        << read_file(swarm.agent_log(id));
  }
  std::cout << "[ measured ] all agents gone "
            << seconds_between(start, std::chrono::steady_clock::now())
            << " s after the sim was killed\n";
  EXPECT_FALSE(std::filesystem::exists(swarm.out() / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(swarm.out() / "trajectory.csv"));
}

TEST(Faults, DuplicateIdIsRefusedAndTheFirstKeepsFlying) {
  // Long: the run must still be going when the duplicate has received the scenario and looked
  // for a live agent with its id (~1-2 s). Unpaced, paper_fig5 runs at 800-2,000 ticks/s
  // here, and a 20 s run (2,000 ticks) once ended first; 6,001 ticks at <= 400 ticks/s last
  // >= 15 s.
  const std::vector<std::string> sets{"t_end=60"};
  LocalSwarm swarm("faults_duplicate", test_domain(8));
  swarm.start_sim("paper_fig5", sets, {"--quiet", "--max-rate", "400"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  const auto sim_log = swarm.dir() / "logs" / "sim.log";
  ASSERT_TRUE(wait_for_text(sim_log, "all 3 agents joined", 60s));
  ChildProcess duplicate({(bin_dir() / "swarm-agent").string(), "--id", "2", "--domain",
                          std::to_string(swarm.domain())},
                         swarm.dir() / "logs" / "agent_2_duplicate.log");
  const auto dup_rc = duplicate.wait_for(30s);
  ASSERT_TRUE(dup_rc.has_value());
  EXPECT_EQ(*dup_rc, 3);
  EXPECT_NE(read_file(duplicate.log()).find("already live"), std::string::npos)
      << read_file(duplicate.log());
  ASSERT_EQ(swarm.wait_all(300s), 0) << read_file(sim_log);
  const nlohmann::json s = swarm.summary();
  EXPECT_EQ(s["distributed"]["losses"].size(), 0u);
  EXPECT_EQ(s["status"], "completed");
  // --max-rate 400: tick k started no sooner than k / 400 s after tick 0.
  EXPECT_LE(s["distributed"]["ticks_per_s"].get<double>(), 401.0) << s["distributed"].dump();
  const auto ref_dir = swarm.dir() / "in_process";
  run_in_process_reference("paper_fig5", sets, ref_dir);
  EXPECT_TRUE(csv_files_agree(ref_dir / "trajectory.csv", swarm.out() / "trajectory.csv", 1e-9));
}

TEST(Faults, AgentsThatNeverJoinFailTheRunClearly) {
  LocalSwarm swarm("faults_missing", test_domain(9));
  const auto start = std::chrono::steady_clock::now();
  swarm.start_sim("paper_fig5", {}, {"--quiet", "--join-timeout", "3"});
  swarm.start_agent(1);
  swarm.start_agent(2);
  const auto rc = swarm.sim().wait_for(60s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1);
  EXPECT_GE(seconds_between(start, std::chrono::steady_clock::now()), 3.0)
      << "the sim gave up before its --join-timeout";
  EXPECT_NE(read_file(swarm.dir() / "logs" / "sim.log").find("agents 3 did not join"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(swarm.out() / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(swarm.out() / "trajectory.csv"));
}

// SIGSTOP until the sim's Control lease of the agent has expired (seen by the probe, whose
// reader has the same lease), then SIGCONT well before the 0.3 s confirmation: a flap, not
// a loss. The run is then exactly the in-process run.
TEST(Faults, BriefStopIsALeaseFlapNotALoss) {
  const std::vector<std::string> sets{"t_end=20"};
  ProbedSwarm ps("faults_flap", 10, sets, {"--quiet", "--max-rate", "200"});
  LocalSwarm& swarm = ps.swarm;
  ASSERT_TRUE(ps.probe->wait_for_tick(200, 60s)) << read_file(ps.sim_log());
  const std::string came_back = "agent 2: liveliness lease expired and came back";
  // Up to 3 stops: should the sim's lease timer fire later than the probe's by more than the
  // 0.1 s below, the agent is back before the sim noticed (no flap: stop again).
  for (int attempt = 1; attempt <= 3; ++attempt) {
    const auto stopped_at = std::chrono::steady_clock::now();
    swarm.agent(2).send(SIGSTOP);
    const auto expired = ps.probe->wait_for_lease_expiry(2, stopped_at, 10s);
    // Give the sim's own lease timer (same lease, same last assertion) a moment to fire
    // too; its loss confirmation comes 0.3 s after it.
    std::this_thread::sleep_for(100ms);
    swarm.agent(2).send(SIGCONT);
    ASSERT_TRUE(expired.has_value()) << "UAV 2's Control lease never expired while stopped";
    std::cout << "[ measured ] lease expired " << seconds_between(stopped_at, *expired)
              << " s after SIGSTOP (stop " << attempt << ")\n";
    if (wait_for_text(ps.sim_log(), came_back, 2s)) break;
    ASSERT_TRUE(swarm.sim().running()) << "the run ended before the sim saw a flap";
  }
  ASSERT_EQ(swarm.wait_all(300s), 0) << read_file(ps.sim_log());
  for (int id : {1, 2, 3}) EXPECT_EQ(swarm.agent(id).wait_for(1s), 0) << read_file(swarm.agent_log(id));
  const nlohmann::json s = swarm.summary();
  EXPECT_GE(s["distributed"]["lease_flaps"].get<int>(), 1) << s["distributed"].dump();
  EXPECT_EQ(s["distributed"]["losses"].size(), 0u) << s["distributed"].dump();
  EXPECT_EQ(s["status"], "completed");
  EXPECT_TRUE(s["events"].empty()) << s["events"].dump();
  EXPECT_NE(read_file(ps.sim_log()).find(came_back), std::string::npos) << read_file(ps.sim_log());
  const auto ref_dir = swarm.dir() / "in_process";
  run_in_process_reference("paper_fig5", sets, ref_dir);
  EXPECT_TRUE(csv_files_agree(ref_dir / "trajectory.csv", swarm.out() / "trajectory.csv", 1e-9));
}

// SIGSTOP for good: UAV 1 is lost like a dead agent. The orphaned vehicle is frozen (every
// column of its rows constant from the loss tick on: state, footprint, and the reference and
// target it last had, as for a vehicle frozen by a fault in-process) and out of the table: the
// two others share both targets at every tick after, and the summary counts it nowhere.
TEST(Faults, LongStopIsALossTheOrphanFrozenAndOutOfTheTable) {
  const std::vector<std::string> sets{"t_end=20"};
  ProbedSwarm ps("faults_long_stop", 11, sets, {"--quiet", "--max-rate", "400"});
  LocalSwarm& swarm = ps.swarm;
  ASSERT_TRUE(ps.probe->wait_for_tick(400, 60s)) << read_file(ps.sim_log());  // holds target 2
  swarm.agent(1).send(SIGSTOP);
  ASSERT_TRUE(wait_for_text(ps.sim_log(), "agent 1 lost", 10s)) << read_file(ps.sim_log());
  const auto rc = swarm.sim().wait_for(300s);
  swarm.agent(1).send(SIGKILL);  // still stopped: it never saw the run end
  ASSERT_EQ(rc, 0) << read_file(ps.sim_log());
  for (int id : {2, 3}) EXPECT_EQ(swarm.agent(id).wait_for(15s), 0) << read_file(swarm.agent_log(id));
  EXPECT_EQ(swarm.agent(1).wait_for(5s), 128 + SIGKILL);

  const nlohmann::json s = swarm.summary();
  ASSERT_EQ(s["distributed"]["losses"].size(), 1u) << s["distributed"].dump();
  const auto& loss = s["distributed"]["losses"][0];
  EXPECT_EQ(loss["uav"], 1);
  EXPECT_LT(loss["silent_s"].get<double>(), kMargin * kLossDetectedS) << "claimed 0.65-0.8 s";
  EXPECT_EQ(s["status"], "completed_with_faults");
  EXPECT_EQ(s["uavs"][0]["status"], "lost");
  EXPECT_TRUE(has_event(s, 1, "lost"));
  EXPECT_FALSE(has_event(s, 1, "rejoined"));
  EXPECT_EQ(s["distributed"]["assignment_mismatch_ticks"], 0);
  for (const auto& f : s["footprint_spread"]) {
    for (const auto& id : f["uavs"]) EXPECT_NE(id, 1) << "the orphan counted at target " << f["target"];
  }

  const auto rows = csv_rows(swarm.out() / "trajectory.csv");
  const double t_loss = loss["t"].get<double>();
  const std::vector<std::string>* frozen = nullptr;
  std::map<double, std::map<int, int>> after;  // t -> id -> assigned, for t >= t_loss
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double t = std::stod(rows[i][0]);
    if (t < t_loss - 1e-9) continue;
    const int id = std::stoi(rows[i][1]);
    after[t][id] = std::stoi(rows[i][14]);
    if (id != 1) continue;
    if (frozen == nullptr) {
      frozen = &rows[i];
      continue;
    }
    for (std::size_t c = 2; c < rows[i].size(); ++c) {
      ASSERT_EQ(rows[i][c], (*frozen)[c]) << "UAV 1's " << rows[0][c] << " changed at t = " << t
                                          << " after its loss at t = " << t_loss;
    }
  }
  ASSERT_NE(frozen, nullptr);
  ASSERT_GT(after.size(), 100u) << "the run ended too soon after the loss to show anything";
  for (const auto& [t, by_id] : after) {
    std::vector<int> held{by_id.at(2), by_id.at(3)};
    std::sort(held.begin(), held.end());
    ASSERT_EQ(held, (std::vector<int>{1, 2}))
        << "at t = " << t << " UAVs 2 and 3 do not share both targets (UAV 1 still in the table?)";
  }
}

// --- one-UAV runs whose agent is the probe ----------------------------------------------------

// A scenario of one UAV (so that the probe alone can be its agent: no rows, no poses).
std::string one_uav_scenario(const std::filesystem::path& dir, double t_end) {
  std::filesystem::create_directories(dir);
  const auto file = dir / "one_uav.yaml";
  std::ofstream(file) << "name: one_uav\nparams: {dt: 0.01, t_end: " << t_end
                      << "}\nuavs:\n  - {id: 1, x: 0, y: 0, z: 20}\ntargets:\n"
                      << "  - {id: 1, x: 10, y: 0}\n";
  return file.string();
}

bool no_outputs(const std::filesystem::path& out) {
  for (const char* f : {"summary.json", "trajectory.csv", "summary.json.partial",
                        "trajectory.csv.partial"}) {
    if (std::filesystem::exists(out / f)) return false;
  }
  return true;
}

// A lockstep tick whose live agent (its leases kept) never answers fails the run after
// --stall-timeout: exit 1, the tick and the silent UAV named, no outputs at all.
TEST(Faults, StalledLockstepTickFailsTheRunWithoutOutputs) {
  LocalSwarm swarm("faults_stall", test_domain(12));
  const std::string scenario = one_uav_scenario(swarm.dir(), 5.0);
  swarm.start_sim(scenario, {}, {"--quiet", "--stall-timeout", "2"});
  SwarmProbe probe(swarm.domain(), 1);
  probe.act_as_agent(1, [](std::int64_t k) { return SwarmProbe::Answer{k < 20, {0, 0, 0}}; });
  const auto rc = swarm.sim().wait_for(60s);
  const auto ended = std::chrono::steady_clock::now();
  ASSERT_EQ(rc, 1) << read_file(swarm.dir() / "logs" / "sim.log");
  const std::string log = read_file(swarm.dir() / "logs" / "sim.log");
  EXPECT_NE(log.find("tick 20 stalled for 2"), std::string::npos) << log;
  EXPECT_NE(log.find("waiting for agents 1"), std::string::npos) << log;
  EXPECT_EQ(probe.controls_sent(), 20u);
  const auto tick20 = probe.tick_arrival(20);
  ASSERT_TRUE(tick20.has_value());
  const double waited = seconds_between(*tick20, ended);
  std::cout << "[ measured ] tick 20 failed " << waited << " s after it was published\n";
  EXPECT_GE(waited, 2.0 - 0.1) << "gave up before --stall-timeout";
  EXPECT_LT(waited, 2.0 * kMargin) << "claimed: --stall-timeout 2";
  EXPECT_TRUE(no_outputs(swarm.out()));
}

// Tick 0 waits max(--stall-timeout, --join-timeout): the agents may still be matching each other.
TEST(Faults, TickZeroWaitsAtLeastTheJoinTimeout) {
  LocalSwarm swarm("faults_tick0", test_domain(13));
  const std::string scenario = one_uav_scenario(swarm.dir(), 5.0);
  swarm.start_sim(scenario, {}, {"--quiet", "--stall-timeout", "1", "--join-timeout", "4"});
  SwarmProbe probe(swarm.domain(), 1);
  probe.act_as_agent(1, [](std::int64_t) { return SwarmProbe::Answer{false, {0, 0, 0}}; });
  const auto rc = swarm.sim().wait_for(60s);
  const auto ended = std::chrono::steady_clock::now();
  ASSERT_EQ(rc, 1) << read_file(swarm.dir() / "logs" / "sim.log");
  const std::string log = read_file(swarm.dir() / "logs" / "sim.log");
  EXPECT_NE(log.find("tick 0 stalled for 4"), std::string::npos) << log;
  const auto tick0 = probe.tick_arrival(0);
  ASSERT_TRUE(tick0.has_value());
  const double waited = seconds_between(*tick0, ended);
  std::cout << "[ measured ] tick 0 failed " << waited << " s after it was published\n";
  EXPECT_GE(waited, 4.0 - 0.1) << "tick 0 gave up before --join-timeout (4 s)";
  EXPECT_LT(waited, 4.0 * kMargin);
  EXPECT_TRUE(no_outputs(swarm.out()));
}

// Realtime: ticks close on the wall clock. The probe-agent answers every tick with one
// constant control except ticks 50..79: those (and any that came late) are counted as missed
// and the previous control is held — the trajectory is that of the constant control from the
// first tick answered in time, to 1e-9; with zero applied instead it would not be.
// Realtime: 60 ticks without a control (50..109) — longer than T_fs = 0.5 s = 50 ticks — so
// the plant applies the stale law, then the safe law (MODEL.md §8) and leaves it when the
// controls return; the summary carries both events.
TEST(Faults, RealtimeCountsMissedControlsAndAppliesTheFailsafe) {
  LocalSwarm swarm("faults_realtime", test_domain(14));
  const std::string scenario = one_uav_scenario(swarm.dir(), 2.0);
  swarm.start_sim(scenario, {}, {"--quiet", "--mode", "realtime"});
  SwarmProbe probe(swarm.domain(), 1, swarm::middleware::RunMode::kRealtime);
  const std::array<double, 3> u{0.5, 0.2, 0.1};
  auto answers = [](std::int64_t k) { return k < 50 || k >= 110; };
  probe.act_as_agent(1, [u, answers](std::int64_t k) { return SwarmProbe::Answer{answers(k), u}; });
  ASSERT_EQ(swarm.sim().wait_for(60s), 0) << read_file(swarm.dir() / "logs" / "sim.log");
  const nlohmann::json s = swarm.summary();
  const auto& d = s["distributed"];
  const auto missed = d["missed_controls"].get<std::uint64_t>();
  EXPECT_GE(missed, 60u) << d.dump();
  EXPECT_LT(missed, 201u) << "not one control arrived in time: " << d.dump();
  EXPECT_EQ(d["missed_controls_by_uav"]["1"].get<std::uint64_t>(), missed) << d.dump();
  EXPECT_NEAR(d["missed_fraction"].get<double>(), static_cast<double>(missed) / 201.0, 1e-12);
  EXPECT_EQ(s["status"], "completed");
  std::vector<std::string> events;
  for (const auto& e : s["events"]) events.push_back(e["event"].get<std::string>());
  EXPECT_EQ(events, (std::vector<std::string>{"failsafe_entered", "failsafe_left"})) << s["events"].dump();

  const auto rows = csv_rows(swarm.out() / "trajectory.csv");
  ASSERT_EQ(rows.size(), 202u);
  const Scenario sc = load_scenario(scenario);
  // The plant's own failsafe on the ticks without a control: before the first one in time
  // (k < k0) and 50..109.
  auto matches_from = [&](int k0) {
    Plant plant(sc);
    for (int k = 0; k <= 200; ++k) {
      const auto& x = plant.vehicles()[0].x;
      for (int c = 0; c < 7; ++c) {
        if (!values_agree(parse_double(rows[static_cast<std::size_t>(k) + 1][2 + c]), x[c], 1e-9)) {
          return false;
        }
      }
      std::optional<InputVector> uk;
      if (k >= k0 && answers(k)) uk = InputVector(u[0], u[1], u[2]);
      plant.step(std::vector<std::optional<InputVector>>{uk});
    }
    return true;
  };
  int k0 = -1;
  for (int k = 0; k < 50 && k0 < 0; ++k) {
    if (matches_from(k)) k0 = k;
  }
  EXPECT_GE(k0, 0) << "the trajectory is not that of the plant's failsafe over the missed ticks";
  std::cout << "[ measured ] " << missed << " controls missed, first one in time at tick " << k0
            << "\n";
}

}  // namespace
}  // namespace swarm::testing
