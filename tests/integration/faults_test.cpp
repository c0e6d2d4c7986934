// Faults of a distributed swarm: a SIGKILLed agent (noticed, its target reassigned, the run
// completes, the loss recorded), the same agent restarted (rejoins and resumes control), the
// sim killed (every agent leaves with a clear message), a duplicate id (refused; the first
// keeps flying) and agents that never join (the run fails clearly).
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
#include "tests/integration/swarm_test_support.hpp"

namespace swarm::testing {
namespace {

namespace mw = swarm::middleware;
namespace msgs = swarm::msgs;

// The sim's RunStatus samples, as a participant that joins mid-run sees them; and when its
// first TickInfo arrived (for the record: see README "Late joiners").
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
        return st.phase() == phase &&
               std::vector<int>(st.live_uavs().begin(), st.live_uavs().end()) == live;
      });
    });
  }
  std::string dump() {
    std::lock_guard lock(m_);
    std::string out;
    for (const auto& st : seen_) {
      out += "phase " + std::to_string(static_cast<int>(st.phase())) + " tick " +
             std::to_string(st.tick()) + " live";
      for (int id : st.live_uavs()) out += " " + std::to_string(id);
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

// Rows of trajectory.csv as (t, id) -> assigned target id.
std::map<std::pair<double, int>, int> assignments(const std::filesystem::path& csv) {
  std::map<std::pair<double, int>, int> out;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) c.push_back(cell);
    out[{std::stod(c[0]), std::stoi(c[1])}] = std::stoi(c[14]);
  }
  return out;
}

TEST(Faults, KilledAgentIsDroppedItsTargetReassignedAndItRejoins) {
  LocalSwarm swarm("faults_kill", 20);
  // Paced (400 ticks/s: the 8,001 ticks take >= 20 s): unpaced, the two remaining agents once
  // finished the run 2 s after the loss, before the restarted agent had rejoined.
  swarm.start_sim("paper_fig5", {}, {"--quiet", "--max-rate", "400"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  const auto sim_log = swarm.dir() / "logs" / "sim.log";
  ASSERT_TRUE(wait_for_text(sim_log, "all 3 agents joined", 60s)) << read_file(sim_log);
  std::this_thread::sleep_for(3s);  // UAV 1 holds target 2 from t ~ 2.4 s on
  swarm.agent(1).send(SIGKILL);
  EXPECT_EQ(swarm.agent(1).wait_for(5s), 128 + SIGKILL);
  ASSERT_TRUE(wait_for_text(sim_log, "agent 1 lost", 10s)) << read_file(sim_log);

  // A participant that joins now, mid-run, learns at once who flies (what a restarted or
  // duplicate agent decides on): the sim's RunStatus without UAV 1.
  const auto observer_start = std::chrono::steady_clock::now();
  RunStatusObserver observer(20);
  EXPECT_TRUE(observer.wait_for(msgs::RUN_RUNNING, {2, 3}, 10s)) << observer.dump();
  std::cout << "[ measured ] a participant joining mid-run had the RunStatus after "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - observer_start)
                   .count()
            << " s\n";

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
  // Not asserted (Fast DDS behaviour, README "Late joiners"): a TickInfo reader that matched
  // mid-run typically got its first sample only when the sim paused — for the rejoin.
  if (const auto first_tick = observer.first_tick_at()) {
    std::cout << "[ measured ] its first TickInfo came "
              << std::chrono::duration<double>(*first_tick - observer_start).count()
              << " s after it joined (agent 1 restarted " << restarted_after_s << " s after)\n";
  }

  const nlohmann::json s = swarm.summary();
  ASSERT_EQ(s["distributed"]["losses"].size(), 1u) << s["distributed"].dump();
  const auto& loss = s["distributed"]["losses"][0];
  EXPECT_EQ(loss["uav"], 1);
  // Detection: the agent's last control to the sim noticing (liveliness lease 0.5 s).
  EXPECT_LT(loss["silent_s"].get<double>(), 5.0);
  std::cout << "[ measured ] loss detected " << loss["silent_s"] << " s after the agent's last control\n";
  bool lost = false, rejoined = false;
  for (const auto& e : s["events"]) {
    lost |= e["uav"] == 1 && e["event"] == "lost";
    rejoined |= e["uav"] == 1 && e["event"] == "rejoined";
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(rejoined);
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
  LocalSwarm swarm("faults_sim_killed", 21);
  swarm.start_sim("paper_fig5", {}, {"--quiet"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  const auto sim_log = swarm.dir() / "logs" / "sim.log";
  ASSERT_TRUE(wait_for_text(sim_log, "all 3 agents joined", 60s));
  std::this_thread::sleep_for(1s);
  swarm.sim().send(SIGKILL);
  EXPECT_EQ(swarm.sim().wait_for(5s), 128 + SIGKILL);
  const auto start = std::chrono::steady_clock::now();
  for (int id : {1, 2, 3}) {
    const auto rc = swarm.agent(id).wait_for(10s);
    ASSERT_TRUE(rc.has_value()) << "agent " << id << " still running 10 s after the sim died";
    EXPECT_EQ(*rc, 1);
    EXPECT_NE(read_file(swarm.agent_log(id)).find("lost the sim"), std::string::npos)
        << read_file(swarm.agent_log(id));
  }
  std::cout << "[ measured ] all agents gone "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
            << " s after the sim was killed\n";
  EXPECT_FALSE(std::filesystem::exists(swarm.out() / "summary.json"));
}

TEST(Faults, DuplicateIdIsRefusedAndTheFirstKeepsFlying) {
  // Long: the run must still be going when the duplicate has received the scenario and looked
  // for a live agent with its id (~1-2 s). Unpaced, paper_fig5 runs at 800-2,000 ticks/s
  // here, and a 20 s run (2,000 ticks) once ended first; 6,001 ticks at <= 400 ticks/s last
  // >= 15 s.
  const std::vector<std::string> sets{"t_end=60"};
  LocalSwarm swarm("faults_duplicate", 22);
  swarm.start_sim("paper_fig5", sets, {"--quiet", "--max-rate", "400"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  const auto sim_log = swarm.dir() / "logs" / "sim.log";
  ASSERT_TRUE(wait_for_text(sim_log, "all 3 agents joined", 60s));
  ChildProcess duplicate({(bin_dir() / "swarm-agent").string(), "--id", "2", "--domain", "22"},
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
  EXPECT_TRUE(trajectories_agree(ref_dir / "trajectory.csv", swarm.out() / "trajectory.csv", 1e-9));
}

TEST(Faults, AgentsThatNeverJoinFailTheRunClearly) {
  LocalSwarm swarm("faults_missing", 23);
  swarm.start_sim("paper_fig5", {}, {"--quiet", "--join-timeout", "3"});
  swarm.start_agent(1);
  swarm.start_agent(2);
  const auto rc = swarm.sim().wait_for(60s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1);
  EXPECT_NE(read_file(swarm.dir() / "logs" / "sim.log").find("agents 3 did not join"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(swarm.out() / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(swarm.out() / "trajectory.csv"));
}

}  // namespace
}  // namespace swarm::testing
