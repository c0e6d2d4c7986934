// Trust in the default mode (docs/trust.md): a stranger — a plain loopback participant of
// this test, not the sim — speaks for the sim and for other UAVs of a running swarm. It
// claims a free seat (and, being seated, a second one), lets its claim lapse; then, with the
// agents flying, writes a TickInfo "finished" at tick 10^12, a UavState, a ScenarioInfo of
// the run and one of another run, a RunStatus naming itself an owner, READYs for a taken and
// an unknown id, and a row and a pose for other UAVs. The run completes equal to the
// in-process run; every forged sample is counted where it landed (the agents' logs, the
// sim's summary.json), and another run's samples are ignored and counted apart.
#include <condition_variable>
#include <iostream>
#include <mutex>

#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"
#include "middleware/dds_node.hpp"
#include "tests/integration/swarm_test_support.hpp"

namespace swarm::testing {
namespace {

namespace mw = swarm::middleware;
namespace msgs = swarm::msgs;
namespace fdds = eprosima::fastdds::dds;

constexpr const char* kRunId = "5eed0f7e57";  // the run id the test gives the sim and agents
constexpr std::uint64_t kRun = 0x5eed0f7e57;

msgs::AgentStatus ready(int uav) {
  msgs::AgentStatus st;
  st.uav_id(uav);
  st.run_id(kRun);
  st.state(msgs::AGENT_READY);
  st.pid(4242);
  return st;
}

TEST(Trust, AStrangerCannotSpeakForTheSimOrForAnotherUav) {
  const int domain = test_domain(24);
  const std::vector<std::string> sets{short_runs() ? "t_end=6" : "t_end=10"};
  LocalSwarm swarm("trust", domain);
  swarm.start_sim("paper_fig5", sets, {"--quiet", "--max-rate", "100", "--run-id", kRunId});
  const auto sim_log = swarm.dir() / "logs" / "sim.log";

  // The stranger, there before the agents (a TickInfo reader matched mid-run may see nothing:
  // docs/protocol.md "Late joiners").
  mw::TransportOptions transport;
  transport.domain_id = static_cast<std::uint32_t>(domain);
  mw::SampleListener<msgs::TickInfo> tick_listener;
  std::mutex m;
  std::condition_variable cv;
  std::int64_t tick = -1;
  tick_listener.on_sample = [&](const msgs::TickInfo& t, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    if (!t.finished()) tick = std::max<std::int64_t>(tick, t.tick());
    cv.notify_all();
  };
  const mw::QosSizing sizing{3, mw::RunMode::kLockstep, 8};
  const mw::QosSizing single{1, mw::RunMode::kLockstep, 8};
  mw::DdsNode node("stranger", transport);
  node.make_reader(mw::TopicId::kTickInfo, sizing, &tick_listener);
  auto* status_writer = node.make_writer(mw::TopicId::kAgentStatus, sizing);
  auto* other_scenario_writer = node.make_writer(mw::TopicId::kScenarioInfo, single);
  auto* forged_scenario_writer = node.make_writer(mw::TopicId::kScenarioInfo, single);
  auto* run_status_writer = node.make_writer(mw::TopicId::kRunStatus, single);
  auto* tick_writer = node.make_writer(mw::TopicId::kTickInfo, sizing);
  auto* state_writer = node.make_writer(mw::TopicId::kUavState, sizing,
                                        mw::get_uav_state_topic(node.participant(), 1, sizing));
  auto* td_writer = node.make_writer(mw::TopicId::kTargetDistances, sizing);
  auto* pose_writer = node.make_partitioned_writer(
      mw::TopicId::kPose, sizing, {mw::pose_partition(1), mw::pose_partition(2), mw::pose_partition(3)});

  // Another run's scenario, there before the agents: told the run (--run-id), none joins it.
  msgs::ScenarioInfo other;
  other.run_id(kRun + 1);
  other.name("not_this_run");
  other.mode("lockstep");
  other.num_uavs(3);
  other.liveliness_lease_s(0.5);
  other_scenario_writer->write(&other);

  // A free seat: the stranger is seated (in this mode nothing tells it from an agent), but
  // one seat per participant; then it stays silent, its AgentStatus lease lapses and the
  // seat is free again before tick 0.
  ASSERT_TRUE(wait_for_text(sim_log, "run 5eed0f7e57", 30s)) << read_file(sim_log);
  msgs::AgentStatus claim = ready(3);
  status_writer->write(&claim);
  ASSERT_TRUE(wait_for_text(sim_log, "agent 3 ready", 30s)) << read_file(sim_log);
  claim = ready(2);
  status_writer->write(&claim);
  ASSERT_TRUE(wait_for_text(sim_log, "refused a READY for uav 2 (pid 4242): its participant flies another UAV", 10s))
      << read_file(sim_log);
  ASSERT_TRUE(wait_for_text(sim_log, "agent 3 lost", 10s)) << read_file(sim_log);

  for (int id : {1, 2, 3}) swarm.start_agent(id, "swarm-agent", "", {"--run-id", kRunId});
  std::int64_t k;
  {
    std::unique_lock lock(m);
    ASSERT_TRUE(cv.wait_for(lock, 60s, [&] { return tick > 200; })) << "the swarm never got going";
    k = tick;
  }

  // For the sim, to every agent: the end of the run, of this run and of another.
  msgs::TickInfo end;
  end.run_id(kRun);
  end.tick(1'000'000'000'000);
  end.t(1e10);
  end.finished(true);
  tick_writer->write(&end);
  end.run_id(kRun + 1);
  tick_writer->write(&end);
  // For the sim, to UAV 1's agent: a state of its own topic.
  msgs::UavState st;
  st.uav_id(1);
  st.run_id(kRun);
  st.tick(k + 30);
  st.t(static_cast<double>(k + 30) * 0.01);
  st.rz(20);
  state_writer->write(&st);
  // For the sim: the run's scenario, and an owner table naming the stranger UAV 2's owner.
  msgs::ScenarioInfo forged = other;
  forged.run_id(kRun);
  forged_scenario_writer->write(&forged);
  msgs::RunStatus rs;
  rs.run_id(kRun);
  rs.phase(msgs::RUN_RUNNING);
  rs.tick(k);
  msgs::LiveUav live;
  live.uav_id(2);
  const auto prefix = node.guid_prefix();
  std::copy(std::begin(prefix.value), std::end(prefix.value), live.participant().begin());
  rs.live_uavs({live});
  run_status_writer->write(&rs);
  // To the sim: READY for a taken id and for an unknown one.
  claim = ready(1);
  status_writer->write(&claim);
  claim = ready(99);
  status_writer->write(&claim);
  // For other UAVs, to every agent: a well-formed row of UAV 2 and pose of UAV 1.
  msgs::TargetDistances td;
  td.uav_id(2);
  td.run_id(kRun);
  td.tick(k + 35);
  td.inside_area(true);
  td.gamma_z(20);
  td.rz(20);
  td.distances({0.5, 0.5});
  td_writer->write(&td);
  msgs::Pose p;
  p.run_id(kRun);
  p.uav_id(1);
  p.tick(k + 36);
  p.rz(20);
  p.gamma_z(20);
  pose_writer->write(&p);

  ASSERT_EQ(swarm.wait_all(300s), 0) << read_file(sim_log);
  for (int id : {1, 2, 3}) {
    SCOPED_TRACE("agent " + std::to_string(id));
    EXPECT_EQ(swarm.agent(id).wait_for(1s), 0) << read_file(swarm.agent_log(id));
    const std::string log = read_file(swarm.agent_log(id));
    EXPECT_NE(log.find("pinned the sim of run 5eed0f7e57"), std::string::npos) << log;
    const auto sim = agent_sim_topic_counts(swarm.agent_log(id));
    ASSERT_FALSE(sim.empty()) << log;
    EXPECT_EQ(sim.at("not_sim.tick_info"), 1) << log;
    EXPECT_EQ(sim.at("not_sim.scenario_info"), 1) << log;
    EXPECT_EQ(sim.at("not_sim.run_status"), 1) << log;
    EXPECT_EQ(sim.at("not_sim.uav_state"), id == 1 ? 1 : 0) << log;
    EXPECT_EQ(sim.at("other_run.tick_info"), 1) << log;
    EXPECT_EQ(sim.at("other_run.scenario_info"), 1) << log;
    const auto r = agent_rejections(swarm.agent_log(id));
    ASSERT_FALSE(r.empty()) << log;
    EXPECT_EQ(r.at("not_owner"), 2) << log;  // the row of UAV 2 and the pose of UAV 1
    EXPECT_EQ(r.at("not_sim"), id == 1 ? 4 : 3) << log;
    EXPECT_EQ(r.at("total"), r.at("not_owner") + r.at("not_sim")) << log;  // nothing else
    std::cout << "[ measured ] agent " << id << ": rejected " << r.at("total") << "\n";
  }
  const nlohmann::json s = swarm.summary();
  EXPECT_EQ(s["status"], "completed") << s.dump();
  EXPECT_EQ(s["distributed"]["losses"].size(), 0u) << s["distributed"].dump();
  const auto& claims = s["distributed"]["rejected_claims"];
  EXPECT_EQ(claims["second_seat"].get<int>(), 1) << claims.dump();
  EXPECT_EQ(claims["taken"].get<int>(), 1) << claims.dump();
  EXPECT_EQ(claims["unknown_id"].get<int>(), 1) << claims.dump();
  // None of it was applied: the run is the in-process run.
  const auto ref_dir = swarm.dir() / "in_process";
  run_in_process_reference("paper_fig5", sets, ref_dir);
  EXPECT_TRUE(csv_files_agree(ref_dir / "trajectory.csv", swarm.out() / "trajectory.csv", 1e-9));
}

}  // namespace
}  // namespace swarm::testing
