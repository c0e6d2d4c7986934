// middleware/participant: the transport checks (loopback accepted, every-interface refused, XML
// profiles loaded or refused, interface mode whitelisting only that address) and the QoS
// sizing of the topics. Creates no DDS participant (participant_pubsub_test does).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "middleware/participant.hpp"
#include "middleware/topics.hpp"
#include "tests/middleware/temp_file.hpp"

namespace swarm::middleware {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using test_support::TempFile;
using test_support::xml_profiles;
using test_support::loopback_profile;

const frtps::UDPv4TransportDescriptor* only_udpv4(const fdds::DomainParticipantQos& qos) {
  const auto& t = qos.transport().user_transports;
  if (t.size() != 1) return nullptr;
  return dynamic_cast<const frtps::UDPv4TransportDescriptor*>(t.front().get());
}

bool all_on(const eprosima::fastrtps::rtps::LocatorList_t& list, const std::string& ip) {
  if (list.empty()) return false;
  for (const Locator_t& loc : list) {
    if (loc.kind != LOCATOR_KIND_UDPv4 || IPLocator::toIPv4string(loc) != ip) return false;
  }
  return true;
}

// ---- loopback mode ----------------------------------------------------------------------

TEST(ParticipantQos, LoopbackIsAcceptedAndLoopbackOnly) {
  const auto qos = make_participant_qos("t", TransportOptions{});
  EXPECT_EQ(qos.name().to_string(), "t");
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  const auto* udp = only_udpv4(qos);
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  EXPECT_EQ(udp->maxInitialPeersRange, 120u);
  const auto& b = qos.wire_protocol().builtin;
  EXPECT_TRUE(all_on(b.metatrafficUnicastLocatorList, "127.0.0.1"));
  EXPECT_TRUE(b.metatrafficMulticastLocatorList.empty());
  EXPECT_TRUE(all_on(b.initialPeersList, "127.0.0.1"));
  EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
  EXPECT_TRUE(every_interface_problems(qos).empty());
  EXPECT_TRUE(loopback_problems(qos).empty());
  EXPECT_NO_THROW(require_not_every_interface(qos));
}

TEST(ParticipantQos, LoopbackPeerRangeFollowsTheOption) {
  TransportOptions o;
  o.max_participants_per_host = 40;
  const auto qos = make_participant_qos("t", o);  // udp points into it: keep it alive
  const auto* udp = only_udpv4(qos);
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->maxInitialPeersRange, 40u);
  for (std::uint32_t bad : {0u, 121u}) {
    o.max_participants_per_host = bad;
    EXPECT_THROW(make_participant_qos("t", o), TransportError) << bad;
  }
}

TEST(ParticipantQos, DomainIdIsChecked) {
  TransportOptions o;
  o.domain_id = 232;  // 7400 + 250 * 232 + 11 + 2 * 119 > 65535
  EXPECT_THROW(make_participant_qos("t", o), TransportError);
  o.domain_id = 231;
  EXPECT_NO_THROW(make_participant_qos("t", o));
}

TEST(ParticipantQos, DiscoveryServerOnLoopback) {
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  TransportOptions o;
  o.domain_id = 7;
  o.discovery = Discovery::kServer;
  o.host_discovery_server = true;
  const auto server = make_participant_qos("server", o);
  const auto& sb = server.wire_protocol().builtin;
  EXPECT_EQ(sb.discovery_config.discoveryProtocol, DiscoveryProtocol_t::SERVER);
  ASSERT_EQ(sb.metatrafficUnicastLocatorList.size(), 1u);
  const Locator_t& listen = *sb.metatrafficUnicastLocatorList.begin();
  EXPECT_EQ(IPLocator::toIPv4string(listen), "127.0.0.1");
  EXPECT_EQ(listen.port, discovery_server_port(7));
  EXPECT_EQ(discovery_server_port(7), 7400u + 250u * 7u);
  EXPECT_TRUE(sb.initialPeersList.empty());
  EXPECT_TRUE(loopback_problems(server).empty());

  o.host_discovery_server = false;
  const auto client = make_participant_qos("client", o);
  const auto& cd = client.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(cd.discoveryProtocol, DiscoveryProtocol_t::CLIENT);
  ASSERT_EQ(cd.m_DiscoveryServers.size(), 1u);
  EXPECT_EQ(cd.m_DiscoveryServers.front().guidPrefix, server.wire_protocol().prefix);
  EXPECT_EQ(cd.m_DiscoveryServers.front().metatrafficUnicastLocatorList.begin()->port,
            listen.port);
  EXPECT_TRUE(loopback_problems(client).empty());

  // Servers of different domains are different servers.
  o.domain_id = 8;
  o.host_discovery_server = true;
  EXPECT_NE(make_participant_qos("server8", o).wire_protocol().prefix, server.wire_protocol().prefix);
  // Only loopback mode has it.
  o.mode = TransportMode::kInterface;
  o.interface_address = "192.0.2.4";
  EXPECT_THROW(make_participant_qos("t", o), TransportError);
}

TEST(ParticipantQos, SocketBuffersFollowTheOption) {
  TransportOptions o;
  o.socket_buffer_bytes = 4u << 20;
  const auto qos = make_participant_qos("t", o);
  const auto* udp = only_udpv4(qos);
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->receiveBufferSize, 4u << 20);
  EXPECT_EQ(udp->sendBufferSize, 4u << 20);
}

// A dead peer's unresolved address (ARP) holds the shared send socket's buffer: a blocking
// send then stalls every writer of the process. Over an interface sends never block and the
// buffers default to 1 MiB (the kernel caps them at net.core.wmem_max / rmem_max); loopback
// keeps blocking sends and the OS default.
TEST(ParticipantQos, InterfaceSendsNeverBlockAndGetLargerBuffers) {
  TransportOptions o;
  o.mode = TransportMode::kInterface;
  o.interface_address = "192.0.2.4";
  const auto qos = make_participant_qos("t", o);  // only_udpv4 points into it: keep it alive
  const auto* udp = only_udpv4(qos);
  ASSERT_NE(udp, nullptr);
  EXPECT_TRUE(udp->non_blocking_send);
  EXPECT_EQ(udp->sendBufferSize, kInterfaceSocketBufferBytes);
  EXPECT_EQ(udp->receiveBufferSize, kInterfaceSocketBufferBytes);
  o.socket_buffer_bytes = 65536;
  const auto set_qos = make_participant_qos("t", o);
  const auto* set = only_udpv4(set_qos);
  ASSERT_NE(set, nullptr);
  EXPECT_EQ(set->sendBufferSize, 65536u);
  const auto loop_qos = make_participant_qos("t", TransportOptions{});
  const auto* loop = only_udpv4(loop_qos);
  ASSERT_NE(loop, nullptr);
  EXPECT_FALSE(loop->non_blocking_send);
  EXPECT_EQ(loop->sendBufferSize, 0u);  // the OS default
}

TEST(TopicQos, LivelinessLeaseFollowsTheSwarmSize) {
  EXPECT_EQ(liveliness_lease_for(1), kLivelinessLeaseS);
  EXPECT_EQ(liveliness_lease_for(15), kLivelinessLeaseS);
  EXPECT_DOUBLE_EQ(liveliness_lease_for(30), 1.0);
  EXPECT_DOUBLE_EQ(liveliness_lease_for(60), 2.0);
  QosSizing sizing{60, RunMode::kLockstep, 8};
  sizing.liveliness_lease_s = liveliness_lease_for(60);
  const auto w = writer_qos(TopicId::kControl, sizing);
  EXPECT_EQ(w.liveliness().kind, fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
  EXPECT_EQ(w.liveliness().lease_duration, Duration_t(2.0));
  EXPECT_EQ(reader_qos(TopicId::kControl, sizing).liveliness().lease_duration, Duration_t(2.0));
  sizing.liveliness_lease_s = 0.0;
  EXPECT_THROW(writer_qos(TopicId::kControl, sizing), std::invalid_argument);
}

TEST(TopicQos, HeartbeatsArePeriodicOnlyAndFollowTheSwarmSize) {
  // Lockstep: about a lossless tick, max(5 ms, N^2 x 0.1 ms); realtime: 2 ms at any N.
  EXPECT_EQ(heartbeat_period_for(1), kLockstepHeartbeatFloorS);
  EXPECT_EQ(heartbeat_period_for(7), kLockstepHeartbeatFloorS);
  EXPECT_DOUBLE_EQ(heartbeat_period_for(10), 0.01);
  EXPECT_DOUBLE_EQ(heartbeat_period_for(30), 0.09);
  EXPECT_DOUBLE_EQ(heartbeat_period_for(100), 1.0);
  for (int n : {1, 10, 30, 100}) {
    EXPECT_EQ(heartbeat_period_for(n, RunMode::kRealtime), kRealtimeHeartbeatS) << n;
  }
  // Over a real interface the lockstep floor is 0.1 s (GAPs over history holes, qos_sizing.hpp).
  EXPECT_EQ(heartbeat_period_for(3, RunMode::kLockstep, true), kLockstepInterfaceHeartbeatFloorS);
  EXPECT_DOUBLE_EQ(heartbeat_period_for(100, RunMode::kLockstep, true), 1.0);
  EXPECT_EQ(heartbeat_period_for(3, RunMode::kRealtime, true), kRealtimeHeartbeatS);
  QosSizing remote{3, RunMode::kLockstep, 8};
  remote.over_interface = true;
  EXPECT_EQ(remote.heartbeat_period(), kLockstepInterfaceHeartbeatFloorS);
  // The default (0) is the swarm's period; an explicit one wins.
  QosSizing sizing{30, RunMode::kLockstep, 8};
  EXPECT_DOUBLE_EQ(sizing.heartbeat_period(), 0.09);
  EXPECT_DOUBLE_EQ((QosSizing{30, RunMode::kRealtime, 8}.heartbeat_period()), kRealtimeHeartbeatS);
  QosSizing faster = sizing;
  faster.heartbeat_period_s = 0.05;
  EXPECT_EQ(writer_qos(TopicId::kControl, faster).reliable_writer_qos().times.heartbeatPeriod,
            Duration_t(0.05));
  faster.heartbeat_period_s = -1.0;
  EXPECT_THROW(writer_qos(TopicId::kControl, faster), std::invalid_argument);
  for (TopicId id : {TopicId::kTickInfo, TopicId::kUavState, TopicId::kTargetDistances,
                     TopicId::kPose, TopicId::kControl, TopicId::kAgentStatus}) {
    const auto w = writer_qos(id, sizing);
    EXPECT_TRUE(w.reliable_writer_qos().disable_heartbeat_piggyback) << topic_name(id);
    EXPECT_EQ(w.reliable_writer_qos().times.heartbeatPeriod, Duration_t(sizing.heartbeat_period()))
        << topic_name(id);
    // A NACK is answered at once and never suppressed; a heartbeat showing a gap likewise.
    EXPECT_EQ(w.reliable_writer_qos().times.nackResponseDelay, Duration_t(0.0)) << topic_name(id);
    EXPECT_EQ(w.reliable_writer_qos().times.nackSupressionDuration, Duration_t(0.0)) << topic_name(id);
    EXPECT_EQ(reader_qos(id, sizing).reliable_reader_qos().times.heartbeatResponseDelay,
              Duration_t(0.0)) << topic_name(id);
  }
}

TEST(ParticipantQos, SharedMemoryAddsOnlyShm) {
  TransportOptions o;
  o.shared_memory = true;
  const auto qos = make_participant_qos("t", o);
  ASSERT_EQ(qos.transport().user_transports.size(), 2u);
  EXPECT_NE(dynamic_cast<const frtps::SharedMemTransportDescriptor*>(
                qos.transport().user_transports[1].get()),
            nullptr);
  EXPECT_TRUE(loopback_problems(qos).empty());
}

// ---- the checks on arbitrary QoS --------------------------------------------------------

TEST(ParticipantQosCheck, LibraryDefaultIsRefused) {
  const fdds::DomainParticipantQos qos;  // builtin transports: every interface + multicast
  EXPECT_FALSE(every_interface_problems(qos).empty());
  EXPECT_FALSE(loopback_problems(qos).empty());
  try {
    require_not_every_interface(qos);
    FAIL() << "library default QoS accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("builtin transports"), std::string::npos) << e.what();
  }
}

TEST(ParticipantQosCheck, SocketTransportWithoutWhitelistIsRefused) {
  fdds::DomainParticipantQos qos;
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<frtps::UDPv4TransportDescriptor>();
  qos.transport().user_transports.push_back(udp);
  EXPECT_FALSE(every_interface_problems(qos).empty());
  udp->interfaceWhiteList = {"0.0.0.0"};
  EXPECT_FALSE(every_interface_problems(qos).empty());
  udp->interfaceWhiteList = {"192.0.2.7"};
  EXPECT_TRUE(every_interface_problems(qos).empty());
  EXPECT_FALSE(loopback_problems(qos).empty());  // a real interface is not loopback
}

TEST(ParticipantQosCheck, ShmOnlyIsNotEveryInterface) {
  fdds::DomainParticipantQos qos;
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(
      std::make_shared<frtps::SharedMemTransportDescriptor>());
  EXPECT_TRUE(every_interface_problems(qos).empty());
}

TEST(ParticipantQosCheck, NonLoopbackLocatorsAreReported) {
  auto qos = make_participant_qos("t", TransportOptions{});
  Locator_t peer;
  IPLocator::setIPv4(peer, 192, 0, 2, 1);
  qos.wire_protocol().builtin.initialPeersList.push_back(peer);
  EXPECT_TRUE(every_interface_problems(qos).empty());
  EXPECT_FALSE(loopback_problems(qos).empty());
  auto no_meta = make_participant_qos("t", TransportOptions{});
  no_meta.wire_protocol().builtin.metatrafficUnicastLocatorList.clear();
  EXPECT_FALSE(loopback_problems(no_meta).empty());  // would announce by multicast
}

// ---- interface mode -----------------------------------------------------------------------

TEST(ParticipantQos, InterfaceModeWhitelistsOnlyThatAddress) {
  TransportOptions o;
  o.mode = TransportMode::kInterface;
  o.interface_address = "192.0.2.10";
  o.peers = {"192.0.2.11"};
  const auto qos = make_participant_qos("t", o);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  const auto* udp = only_udpv4(qos);
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"192.0.2.10"});
  EXPECT_TRUE(all_on(qos.wire_protocol().builtin.initialPeersList, "192.0.2.11"));
  EXPECT_TRUE(every_interface_problems(qos).empty());
  EXPECT_FALSE(loopback_problems(qos).empty());
}

TEST(ParticipantQos, InterfaceModeNeedsOneIpv4Address) {
  TransportOptions o;
  o.mode = TransportMode::kInterface;
  for (const char* bad : {"", "0.0.0.0", "eth0", "::1", "10.0.0"}) {
    o.interface_address = bad;
    EXPECT_THROW(make_participant_qos("t", o), TransportError) << bad;
  }
  o.interface_address = "192.0.2.10";
  o.peers = {"not-an-ip"};
  EXPECT_THROW(make_participant_qos("t", o), TransportError);
}

// ---- XML profile mode ---------------------------------------------------------------------

TEST(ParticipantXml, MissingProfileFileIsRefused) {
  TransportOptions o;
  o.mode = TransportMode::kXmlProfile;
  o.profile_file = "/nonexistent/swarm_profiles.xml";
  try {
    create_participant("t", o);
    FAIL() << "missing profile accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(ParticipantXml, UnparsableProfileFileIsRefused) {
  const TempFile f("garbage.xml", "<dds><profiles><participant profile_name=");
  TransportOptions o;
  o.mode = TransportMode::kXmlProfile;
  o.profile_file = f.path();
  try {
    make_participant_qos("t", o);
    FAIL() << "unparsable profile accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("could not be parsed"), std::string::npos) << e.what();
  }
}

TEST(ParticipantXml, ProfileWithBuiltinTransportsIsRefused) {
  // A profile that looks right but leaves the builtin transports on.
  const TempFile f("builtin.xml", xml_profiles(R"(
    <participant profile_name="swarm_test_builtin">
      <rtps><name>looks_fine</name></rtps>
    </participant>)"));
  TransportOptions o;
  o.mode = TransportMode::kXmlProfile;
  o.profile_file = f.path();
  o.profile_name = "swarm_test_builtin";
  try {
    create_participant("t", o);
    FAIL() << "builtin-transport profile accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("every network interface"), std::string::npos)
        << e.what();
  }
  o.profile_name = "no_such_profile";
  EXPECT_THROW(make_participant_qos("t", o), TransportError);
}

TEST(ParticipantXml, LoopbackProfileIsAcceptedAndApplied) {
  const TempFile f("loopback.xml", loopback_profile("swarm_test_loopback"));
  TransportOptions o;
  o.mode = TransportMode::kXmlProfile;
  o.profile_file = f.path();
  o.profile_name = "swarm_test_loopback";
  o.domain_id = 228;
  const auto qos = make_participant_qos("xml", o);
  const auto* udp = only_udpv4(qos);
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  EXPECT_EQ(udp->maxInitialPeersRange, 16u);
  EXPECT_TRUE(loopback_problems(qos).empty());
}

TEST(TransportEnv, NonLoopbackDiscoveryServerIsRefused) {
  const char* old = std::getenv("ROS_DISCOVERY_SERVER");
  const std::string saved = old ? old : "";
  setenv("ROS_DISCOVERY_SERVER", "192.0.2.9:11811", 1);
  EXPECT_THROW(make_participant_qos("t", TransportOptions{}), TransportError);
  setenv("ROS_DISCOVERY_SERVER", "127.0.0.1:11811;localhost:11812", 1);
  EXPECT_NO_THROW(make_participant_qos("t", TransportOptions{}));
  if (old) {
    setenv("ROS_DISCOVERY_SERVER", saved.c_str(), 1);
  } else {
    unsetenv("ROS_DISCOVERY_SERVER");
  }
}

}  // namespace
}  // namespace swarm::middleware
