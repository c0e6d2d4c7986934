// Bad samples on the wire, published by a foreign test participant into a running swarm:
// NaN/Inf (also inside a distance list), unknown uav ids, stale and future ticks, malformed
// rows and controls, well-formed samples from a participant that is not that UAV's agent,
// and samples of another run. Each is rejected for ITS reason (the agent's log line for that
// very sample; the sim's counters exactly) or, of another run, ignored without a count; none
// is applied (the run still equals the in-process one), and nothing crashes. A second sim on
// the same domain does not mix with a running swarm.
#include <cmath>
#include <condition_variable>
#include <iostream>
#include <limits>
#include <mutex>
#include <thread>

#include "middleware/dds_node.hpp"
#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"
#include "tests/integration/swarm_test_support.hpp"

namespace swarm::testing {
namespace {

namespace mw = swarm::middleware;
namespace msgs = swarm::msgs;
namespace fdds = eprosima::fastdds::dds;

// The reason an agent logged for rejecting the sample of `topic` with this uav id and tick
// ("" if it logged none). Agents log their first 20 rejections: "[agent N] rejected a TOPIC
// sample (uav_id U, tick T): REASON".
std::string rejection_reason(const std::string& log, const std::string& topic, int uav,
                             std::int64_t tick) {
  const std::string key = "rejected a " + topic + " sample (uav_id " + std::to_string(uav) +
                          ", tick " + std::to_string(tick) + "): ";
  const auto at = log.find(key);
  if (at == std::string::npos) return "";
  const auto from = at + key.size();
  std::string why = log.substr(from, log.find('\n', from) - from);
  const auto note = why.find(" (further rejections only counted)");
  return note == std::string::npos ? why : why.substr(0, note);
}

TEST(WireInput, BadSamplesAreRejectedForTheirReasonAndNeverApplied) {
  const int domain = test_domain(15);
  const std::vector<std::string> sets{short_runs() ? "t_end=6" : "t_end=12"};
  LocalSwarm swarm("wire_input", domain);
  // Paced: the samples below must reach the agents while their ticks are still ahead.
  swarm.start_sim("paper_fig5", sets, {"--quiet", "--max-rate", "100"});

  // The intruder: a loopback participant on the same domain, there before the agents (a
  // reader that matches a lockstep run mid-run may get no TickInfo: docs/protocol.md "Late
  // joiners").
  mw::TransportOptions transport;
  transport.domain_id = static_cast<std::uint32_t>(domain);
  mw::SampleListener<msgs::ScenarioInfo> scenario_listener;
  mw::SampleListener<msgs::TickInfo> tick_listener;
  std::mutex m;
  std::condition_variable cv;
  std::uint64_t run_id = 0;
  std::int64_t tick = -1;
  scenario_listener.on_sample = [&](const msgs::ScenarioInfo& s, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    run_id = s.run_id();
    cv.notify_all();
  };
  tick_listener.on_sample = [&](const msgs::TickInfo& t, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    if (!t.finished()) tick = std::max<std::int64_t>(tick, t.tick());
    cv.notify_all();
  };
  const mw::QosSizing sizing{3, mw::RunMode::kLockstep, 8};
  mw::DdsNode node("wire-intruder", transport);
  node.make_reader(mw::TopicId::kScenarioInfo, mw::QosSizing{1, mw::RunMode::kLockstep, 8},
                   &scenario_listener);
  node.make_reader(mw::TopicId::kTickInfo, sizing, &tick_listener);
  auto* td_writer = node.make_writer(mw::TopicId::kTargetDistances, sizing);
  // Poses reach an agent only through its partition: write into every agent's.
  auto* pose_writer = node.make_partitioned_writer(
      mw::TopicId::kPose, sizing,
      {mw::pose_partition(1), mw::pose_partition(2), mw::pose_partition(3)});
  auto* control_writer = node.make_writer(mw::TopicId::kControl, sizing);
  {
    std::unique_lock lock(m);
    ASSERT_TRUE(cv.wait_for(lock, 60s, [&] { return run_id != 0; })) << "no ScenarioInfo";
  }
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  std::uint64_t rid;
  std::int64_t k;
  {
    std::unique_lock lock(m);
    ASSERT_TRUE(cv.wait_for(lock, 60s, [&] { return tick > 200; })) << "the swarm never got going";
    rid = run_id;
    k = tick;
  }
  auto now = [&] {
    std::lock_guard lock(m);
    return tick;
  };
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  // Each sample has a tick of its own (k + 30 ...: still ahead of the swarm when it arrives,
  // 100 ticks/s), so that its log line says what became of it.
  auto td = [&](int uav, std::int64_t at, double gx, std::vector<double> d,
                std::uint64_t of_run) {
    msgs::TargetDistances s;
    s.uav_id(uav);
    s.run_id(of_run);
    s.tick(at);
    s.inside_area(true);
    s.gamma_x(gx);
    s.gamma_y(0);
    s.gamma_z(20);
    s.distances(std::move(d));
    td_writer->write(&s);
  };
  struct Expect {
    std::string topic;
    int uav;
    std::int64_t tick;
    std::string reason[3];  // at agents 1, 2, 3
  };
  const std::string nonfinite = "non-finite value", unknown = "unknown uav id",
                    not_owner = "not from the owner of that uav id";
  std::vector<Expect> expect;
  td(2, k + 30, nan, {1, 2}, rid);
  expect.push_back({"TargetDistances", 2, k + 30, {nonfinite, nonfinite, nonfinite}});
  td(99, k + 31, 0, {1, 2}, rid);
  expect.push_back({"TargetDistances", 99, k + 31, {unknown, unknown, unknown}});
  td(2, k - 100, 0, {1, 2}, rid);
  expect.push_back({"TargetDistances", 2, k - 100, {"stale tick", "stale tick", "stale tick"}});
  td(2, k + 1000, 0, {1, 2}, rid);
  expect.push_back({"TargetDistances", 2, k + 1000, {"future tick", "future tick", "future tick"}});
  td(2, k + 32, 0, {1}, rid);  // one distance for two targets
  const std::string wrong = "wrong number of distances";
  expect.push_back({"TargetDistances", 2, k + 32, {wrong, wrong, wrong}});
  td(2, k + 33, 0, {1, nan}, rid);  // NaN inside the list
  expect.push_back({"TargetDistances", 2, k + 33, {nonfinite, nonfinite, nonfinite}});
  td(2, k + 34, 0, {1, -2}, rid);
  const std::string negative = "negative distance";
  expect.push_back({"TargetDistances", 2, k + 34, {negative, negative, negative}});
  td(2, k + 35, 0, {0.5, 0.5}, rid);  // well-formed, not from UAV 2's agent
  expect.push_back({"TargetDistances", 2, k + 35, {not_owner, not_owner, not_owner}});
  td(2, k + 36, nan, {nan, nan}, rid + 1);  // another run: ignored, not counted
  expect.push_back({"TargetDistances", 2, k + 36, {"", "", ""}});
  msgs::Pose p;
  p.run_id(rid);
  p.uav_id(2);
  p.tick(k + 37);
  p.rx(inf);
  pose_writer->write(&p);  // UAV 2's own agent refuses it before looking at its content
  expect.push_back({"Pose", 2, k + 37, {nonfinite, not_owner, nonfinite}});
  p.rx(0);
  p.uav_id(98);
  p.tick(k + 38);
  pose_writer->write(&p);
  expect.push_back({"Pose", 98, k + 38, {unknown, unknown, unknown}});
  p.uav_id(1);
  p.tick(k + 39);
  pose_writer->write(&p);  // finite, from a participant that is not UAV 1's agent
  expect.push_back({"Pose", 1, k + 39, {not_owner, not_owner, not_owner}});

  // Controls, to the sim (it logs none: its counters are checked exactly below).
  msgs::Control c;
  c.run_id(rid);
  c.uav_id(1);
  c.tick(now());
  c.u1(nan);
  control_writer->write(&c);  // nonfinite
  c.run_id(rid + 1);
  control_writer->write(&c);  // another run: ignored
  c.run_id(rid);
  c.uav_id(77);
  c.u1(0);
  control_writer->write(&c);  // unknown id
  c.uav_id(1);
  c.assigned_target(7);       // paper_fig5 has targets 0 and 1 (and -1, the centroid)
  control_writer->write(&c);  // malformed
  c.assigned_target(0);
  msgs::TableAssignment a1, a2;
  a1.uav_id(2);
  a1.target_index(1);
  a2.uav_id(1);
  a2.target_index(0);
  c.table_assignment({a1, a2});  // not by increasing id (sim/control_check.hpp)
  control_writer->write(&c);     // malformed
  c.table_assignment({});
  c.tick(k + 1000);
  control_writer->write(&c);  // future
  c.tick(now());
  c.u1(1e3);
  control_writer->write(&c);  // well-formed, not from UAV 1's agent
  c.uav_id(2);
  c.tick(k - 100);
  control_writer->write(&c);  // stale and not from UAV 2's agent: content first, so it is
                              // a late one (distributed.late_controls), as an owner's would be

  ASSERT_EQ(swarm.wait_all(300s), 0) << read_file(swarm.dir() / "logs" / "sim.log");
  for (int id : {1, 2, 3}) {
    SCOPED_TRACE("agent " + std::to_string(id));
    const std::string log = read_file(swarm.agent_log(id));
    for (const Expect& e : expect) {
      EXPECT_EQ(rejection_reason(log, e.topic, e.uav, e.tick), e.reason[id - 1])
          << e.topic << " of uav " << e.uav << " at tick " << e.tick;
    }
    const auto r = agent_rejections(swarm.agent_log(id));
    ASSERT_FALSE(r.empty()) << log;
    // Exactly the samples above: nothing else was rejected, nothing twice.
    EXPECT_EQ(r.at("total"), 11) << log;
  }
  const nlohmann::json s = swarm.summary();
  const auto& rc = s["distributed"]["rejected_controls"];
  EXPECT_EQ(rc["nonfinite"].get<int>(), 1) << rc.dump();
  EXPECT_EQ(rc["unknown_id"].get<int>(), 1) << rc.dump();
  EXPECT_EQ(rc["malformed"].get<int>(), 2) << rc.dump();
  EXPECT_EQ(rc["future"].get<int>(), 1) << rc.dump();
  // The stale one is late whoever sent it (sim/control_check.hpp). The current one from the
  // intruder is not_owner if it arrives while its tick is open, late if the sim has moved on
  // (a race with the agents' answers); nothing else was late (no round was repeated).
  const int late = s["distributed"]["late_controls"].get<int>();
  EXPECT_GE(late, 1) << "the stale control from a non-owner was not counted late: " << s["distributed"].dump();
  EXPECT_EQ(rc["not_owner"].get<int>() + late, 2) << s["distributed"].dump();
  std::cout << "[ measured ] not_owner " << rc["not_owner"] << ", late_controls " << late << "\n";
  // None of it was applied: the run is the in-process run.
  const auto ref_dir = swarm.dir() / "in_process";
  run_in_process_reference("paper_fig5", sets, ref_dir);
  EXPECT_TRUE(csv_files_agree(ref_dir / "trajectory.csv", swarm.out() / "trajectory.csv", 1e-9));
}

// A second sim started on the domain of a running swarm gets none of its agents (their
// AgentStatus carries the other run's id), fails after its join timeout, and the running
// swarm flies on undisturbed: two swarms on one domain never mix (idl/swarm_msgs.idl).
TEST(WireInput, ASecondSimOnTheDomainDoesNotMixWithARunningSwarm) {
  const std::vector<std::string> sets{"t_end=12"};
  LocalSwarm swarm("two_swarms", test_domain(16));
  swarm.start_sim("paper_fig5", sets, {"--quiet", "--max-rate", "150"});  // >= 8 s
  for (int id : {1, 2, 3}) swarm.start_agent(id);
  const auto sim_log = swarm.dir() / "logs" / "sim.log";
  ASSERT_TRUE(wait_for_text(sim_log, "all 3 agents joined", 60s)) << read_file(sim_log);
  ChildProcess second({(bin_dir() / "swarm-sim").string(), "paper_fig5", "--out",
                       (swarm.dir() / "second_out").string(), "--domain",
                       std::to_string(swarm.domain()), "--quiet", "--join-timeout", "3"},
                      swarm.dir() / "logs" / "second_sim.log");
  const auto second_rc = second.wait_for(60s);
  EXPECT_TRUE(swarm.sim().running()) << "the first run ended before the second sim gave up";
  ASSERT_TRUE(second_rc.has_value());
  EXPECT_EQ(*second_rc, 1) << read_file(second.log());
  EXPECT_NE(read_file(second.log()).find("agents 1 2 3 did not join"), std::string::npos)
      << read_file(second.log());
  EXPECT_FALSE(std::filesystem::exists(swarm.dir() / "second_out" / "summary.json"));

  ASSERT_EQ(swarm.wait_all(300s), 0) << read_file(sim_log);
  for (int id : {1, 2, 3}) EXPECT_EQ(swarm.agent(id).wait_for(1s), 0) << read_file(swarm.agent_log(id));
  const nlohmann::json s = swarm.summary();
  EXPECT_EQ(s["status"], "completed");
  EXPECT_EQ(s["distributed"]["losses"].size(), 0u);
  for (int id : {1, 2, 3}) EXPECT_EQ(agent_rejections(swarm.agent_log(id)).at("total"), 0);
  const auto ref_dir = swarm.dir() / "in_process";
  run_in_process_reference("paper_fig5", sets, ref_dir);
  EXPECT_TRUE(csv_files_agree(ref_dir / "trajectory.csv", swarm.out() / "trajectory.csv", 1e-9));
}

}  // namespace
}  // namespace swarm::testing
