// Bad samples on the wire, published by a foreign test participant into a running swarm:
// NaN/Inf, unknown uav ids, stale and future ticks, and well-formed samples from a participant
// that is not that UAV's agent. Every one is rejected and counted, none is applied (the run
// still equals the in-process one), and nothing crashes.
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

TEST(WireInput, BadSamplesAreRejectedCountedAndNeverApplied) {
  const int domain = 30;
  const std::vector<std::string> sets{short_runs() ? "t_end=4" : "t_end=12"};
  LocalSwarm swarm("wire_input", domain);
  swarm.start_sim("paper_fig5", sets, {"--quiet"});
  for (int id : {1, 2, 3}) swarm.start_agent(id);

  // The intruder: a loopback participant on the same domain.
  mw::TransportOptions transport;
  transport.domain_id = domain;
  mw::SampleListener<msgs::ScenarioInfo> scenario_listener;
  mw::SampleListener<msgs::TickInfo> tick_listener;
  std::mutex m;
  std::uint64_t run_id = 0;
  std::int64_t tick = -1;
  scenario_listener.on_sample = [&](const msgs::ScenarioInfo& s, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    run_id = s.run_id();
  };
  tick_listener.on_sample = [&](const msgs::TickInfo& t, const fdds::SampleInfo&) {
    std::lock_guard lock(m);
    tick = std::max<std::int64_t>(tick, t.tick());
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

  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard lock(m);
      if (run_id != 0 && tick > 200) break;
    }
    std::this_thread::sleep_for(20ms);
  }
  std::uint64_t rid;
  std::int64_t k;
  {
    std::lock_guard lock(m);
    rid = run_id;
    k = tick;
  }
  ASSERT_GT(k, 200) << "the swarm never got going";
  const double nan = std::nan("");
  auto td = [&](int uav, std::int64_t at, double gx, std::vector<double> d) {
    msgs::TargetDistances s;
    s.uav_id(uav);
    s.run_id(rid);
    s.tick(at);
    s.inside_area(true);
    s.gamma_x(gx);
    s.gamma_y(0);
    s.gamma_z(20);
    s.distances(std::move(d));
    td_writer->write(&s);
  };
  td(2, k + 1, nan, {1, 2});                    // nonfinite
  td(99, k + 1, 0, {1, 2});                     // unknown id
  td(2, k - 100, 0, {1, 2});                    // stale tick
  td(2, k + 1000, 0, {1, 2});                   // future tick
  td(2, k + 1, 0, {1});                         // malformed: one distance for two targets
  msgs::Pose p;
  p.uav_id(2);
  p.run_id(rid);
  p.tick(k + 1);
  p.rx(std::numeric_limits<double>::infinity());
  pose_writer->write(&p);                       // nonfinite
  msgs::Control c;
  c.uav_id(1);
  c.run_id(rid);
  c.tick(k + 1);
  c.u1(nan);
  control_writer->write(&c);                    // nonfinite
  c.uav_id(77);
  c.u1(0);
  control_writer->write(&c);                    // unknown id
  c.uav_id(1);
  c.tick(k + 1000);
  control_writer->write(&c);                    // future
  // Well-formed samples from a participant that is not that UAV's agent. The swarm moves
  // on ~500 ticks/s, so send them for a while at the tick it is at.
  for (int i = 0; i < 40; ++i) {
    std::int64_t now;
    {
      std::lock_guard lock(m);
      now = tick;
    }
    td(2, now, 0, {0.5, 0.5});
    c.tick(now);
    c.u1(1e3);
    control_writer->write(&c);
    std::this_thread::sleep_for(5ms);
  }

  ASSERT_EQ(swarm.wait_all(300s), 0) << read_file(swarm.dir() / "logs" / "sim.log");
  for (int id : {1, 2, 3}) {
    const auto r = agent_rejections(swarm.agent_log(id));
    ASSERT_FALSE(r.empty()) << read_file(swarm.agent_log(id));
    SCOPED_TRACE("agent " + std::to_string(id));
    EXPECT_GE(r.at("nonfinite"), id == 2 ? 1 : 2);  // UAV 2's own id: its pose is "not owner"
    EXPECT_GE(r.at("unknown_id"), 1);
    EXPECT_GE(r.at("future"), 1);
    EXPECT_GE(r.at("malformed"), 1);
    EXPECT_GE(r.at("not_owner"), 1);
  }
  // Stale: agents past tick k - 100 count it (all of them are).
  EXPECT_GE(agent_rejections(swarm.agent_log(1)).at("stale"), 1);
  const nlohmann::json s = swarm.summary();
  const auto& rc = s["distributed"]["rejected_controls"];
  EXPECT_GE(rc["nonfinite"].get<int>(), 1);
  EXPECT_GE(rc["unknown_id"].get<int>(), 1);
  EXPECT_GE(rc["future"].get<int>(), 1);
  EXPECT_GE(rc["not_owner"].get<int>(), 1);
  // None of it was applied: the run is the in-process run.
  const auto ref_dir = swarm.dir() / "in_process";
  run_in_process_reference("paper_fig5", sets, ref_dir);
  EXPECT_TRUE(trajectories_agree(ref_dir / "trajectory.csv", swarm.out() / "trajectory.csv", 1e-9));
}

}  // namespace
}  // namespace swarm::testing
