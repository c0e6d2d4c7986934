// middleware/participant over real UDP on loopback: two participants in one process exchange
// a durable fragmented ScenarioInfo and 20 keyed UavState instances, directly (domain 229),
// through the discovery server (domain 227), and a participant is created from a loopback
// XML profile (domain 228). Integration, RUN_SERIAL: it binds the domains' ports.
// Run new DDS configurations under /work/shared/tools/netsandbox first (this test is clean).
#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <string>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "idl/swarm_msgs.h"
#include "middleware/participant.hpp"
#include "middleware/topics.hpp"
#include "tests/middleware/temp_file.hpp"

namespace swarm::middleware {
namespace {

namespace fdds = eprosima::fastdds::dds;

// ---- two participants in one process over the loopback configuration ----------------------

template <class Pred>
bool wait_until(Pred pred, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

// A durable, fragmented ScenarioInfo written before its reader exists, and 20 keyed UavState
// instances, from a participant with `pub_o` to one with `sub_o`.
void expect_pub_sub(const TransportOptions& pub_o, const TransportOptions& sub_o) {
  // Same process: without this Fast DDS delivers in-process and never touches the transport.
  eprosima::fastrtps::LibrarySettingsAttributes lib;
  lib.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);
  const QosSizing sizing{20, RunMode::kLockstep, 8};

  auto pub_p = create_participant("test_pub", pub_o);
  EXPECT_TRUE(loopback_problems(pub_p->get_qos()).empty());
  auto* pub = pub_p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  ASSERT_NE(pub, nullptr);

  // ScenarioInfo (TRANSIENT_LOCAL, > 64 KiB: fragmented) written before the reader exists.
  auto* info_writer = pub->create_datawriter(
      get_topic(*pub_p, TopicId::kScenarioInfo, sizing), writer_qos(TopicId::kScenarioInfo, sizing));
  ASSERT_NE(info_writer, nullptr);
  swarm::msgs::ScenarioInfo info;
  info.run_id(0x1234567890abcdefULL);
  info.name("pubsub");
  info.scenario_yaml(std::vector<std::uint8_t>(100000, 'y'));
  info.mode("lockstep");
  info.num_uavs(20);
  ASSERT_EQ(info_writer->write(&info), true);

  // UavState: 20 keyed instances (more than the Fast DDS default max_instances of 10).
  auto* state_writer = pub->create_datawriter(get_topic(*pub_p, TopicId::kUavState, sizing),
                                              writer_qos(TopicId::kUavState, sizing));
  ASSERT_NE(state_writer, nullptr);

  auto sub_p = create_participant("test_sub", sub_o);
  auto* sub = sub_p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  ASSERT_NE(sub, nullptr);
  auto* info_reader = sub->create_datareader(get_topic(*sub_p, TopicId::kScenarioInfo, sizing),
                                             reader_qos(TopicId::kScenarioInfo, sizing));
  auto* all_reader = sub->create_datareader(get_topic(*sub_p, TopicId::kUavState, sizing),
                                            reader_qos(TopicId::kUavState, sizing));
  ASSERT_NE(info_reader, nullptr);
  ASSERT_NE(all_reader, nullptr);

  // The late joiner gets the durable scenario.
  swarm::msgs::ScenarioInfo got;
  fdds::SampleInfo si;
  ASSERT_TRUE(wait_until(
      [&] { return info_reader->take_next_sample(&got, &si) == ReturnCode_t::RETCODE_OK; }, 10.0));
  EXPECT_EQ(got.run_id(), info.run_id());
  EXPECT_EQ(got.scenario_yaml().size(), 100000u);
  EXPECT_EQ(got.num_uavs(), 20);

  ASSERT_TRUE(wait_until(
      [&] {
        fdds::PublicationMatchedStatus ps;
        state_writer->get_publication_matched_status(ps);
        return ps.current_count == 1;
      },
      10.0));
  for (int id = 0; id < 20; ++id) {
    swarm::msgs::UavState s;
    s.uav_id(id);
    s.tick(0);
    s.rx(1.5 * id);
    ASSERT_EQ(state_writer->write(&s), true);
  }
  std::set<int> seen;
  ASSERT_TRUE(wait_until(
      [&] {
        swarm::msgs::UavState s;
        while (all_reader->take_next_sample(&s, &si) == ReturnCode_t::RETCODE_OK) {
          if (si.valid_data) seen.insert(s.uav_id());
        }
        return seen.size() == 20u;
      },
      10.0));
  EXPECT_EQ(seen.size(), 20u);
}

TEST(ParticipantPubSub, TwoParticipantsOnLoopback) {
  TransportOptions o;
  o.domain_id = 229;  // this test's own domain
  expect_pub_sub(o, o);
}

TEST(ParticipantPubSub, TwoParticipantsThroughTheDiscoveryServer) {
  TransportOptions server;
  server.domain_id = 227;  // this test's own domain
  server.discovery = Discovery::kServer;
  server.host_discovery_server = true;
  TransportOptions client = server;
  client.host_discovery_server = false;
  expect_pub_sub(server, client);
}

TEST(ParticipantXml, LoopbackProfileCreatesAParticipant) {
  const test_support::TempFile f("loopback_create.xml", test_support::loopback_profile("swarm_test_loopback_create"));
  TransportOptions o;
  o.mode = TransportMode::kXmlProfile;
  o.profile_file = f.path();
  o.profile_name = "swarm_test_loopback_create";
  o.domain_id = 228;  // this test's own domain
  ParticipantPtr p;
  ASSERT_NO_THROW(p = create_participant("xml", o));
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(loopback_problems(p->get_qos()).empty());
}

}  // namespace
}  // namespace swarm::middleware
