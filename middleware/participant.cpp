#include "middleware/participant.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <utility>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/transport/SocketTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>

#include "middleware/peer_resolution.hpp"

namespace swarm::middleware {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorList_t;

namespace {

bool is_loopback_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1 && (ntohl(a.s_addr) >> 24) == 127;
}

bool is_wildcard(const std::string& s) {
  return s.empty() || s == "0.0.0.0" || s == "::" || s == "*";
}

Locator_t udpv4_locator(const std::string& ip, std::uint32_t port = 0) {
  Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(loc, ip);
  loc.port = port;  // 0: Fast DDS fills in the well-known port of the participant id
  return loc;
}

std::string locator_str(const Locator_t& loc) {
  std::ostringstream s;
  s << loc;
  return s.str();
}

void check_descriptor(const frtps::TransportDescriptorInterface* d, const std::string& where,
                      std::vector<std::string>& problems) {
  if (d == nullptr) {
    problems.push_back(where + ": null transport descriptor");
    return;
  }
  if (dynamic_cast<const frtps::SharedMemTransportDescriptor*>(d) != nullptr) return;
  if (const auto* chain = dynamic_cast<const frtps::ChainingTransportDescriptor*>(d)) {
    check_descriptor(chain->low_level_descriptor.get(), where + " (chained)", problems);
    return;
  }
  if (const auto* sock = dynamic_cast<const frtps::SocketTransportDescriptor*>(d)) {
    if (sock->interfaceWhiteList.empty()) {
      problems.push_back(where +
                         ": socket transport with an empty interface whitelist uses every "
                         "network interface");
    }
    for (const auto& entry : sock->interfaceWhiteList) {
      if (is_wildcard(entry)) {
        problems.push_back(where + ": interface whitelist entry '" + entry +
                           "' means every interface");
      }
    }
    return;
  }
  problems.push_back(where + ": transport type not known to this check (refused)");
}

bool locator_is_loopback(const Locator_t& loc) {
  switch (loc.kind) {
    case LOCATOR_KIND_SHM:
      return true;
    case LOCATOR_KIND_UDPv4:
    case LOCATOR_KIND_TCPv4:
      return IPLocator::toIPv4string(loc).rfind("127.", 0) == 0;
    case LOCATOR_KIND_UDPv6:
    case LOCATOR_KIND_TCPv6:
      return IPLocator::isLocal(loc);
    default:
      return false;
  }
}

void check_locators(const LocatorList_t& list, const std::string& what, bool multicast_allowed,
                    std::vector<std::string>& problems) {
  for (const Locator_t& loc : list) {
    if (!multicast_allowed && IPLocator::isMulticast(loc)) {
      problems.push_back(what + ": multicast locator " + locator_str(loc));
    } else if (!IPLocator::isMulticast(loc) && !locator_is_loopback(loc)) {
      problems.push_back(what + ": locator " + locator_str(loc) + " is not on loopback");
    }
  }
}

std::string join(const std::vector<std::string>& v, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i != 0) out += sep;
    out += v[i];
  }
  return out;
}

// ROS_DISCOVERY_SERVER turns a SIMPLE participant into a discovery-server client in 2.9.
void check_discovery_server_env(const TransportOptions& o) {
  const char* env = std::getenv("ROS_DISCOVERY_SERVER");
  if (env == nullptr || *env == '\0' || o.mode != TransportMode::kLoopback) return;
  std::stringstream ss(env);
  std::string entry;
  while (std::getline(ss, entry, ';')) {
    if (entry.empty()) continue;
    const std::string host = entry.substr(0, entry.find(':'));
    if (host != "localhost" && !is_loopback_ipv4(host)) {
      throw TransportError("ROS_DISCOVERY_SERVER='" + std::string(env) +
                           "' names a non-loopback server; loopback mode refuses to start "
                           "(unset it, or use --dds-interface / --dds-profile)");
    }
  }
}

// Fixed GUID prefix of the loopback discovery server of a domain (clients name it with its
// locator): Fast DDS's default server prefix "44.53.00.5f..." with the domain id in byte 2,
// so the servers of two domains never look like the same one.
eprosima::fastrtps::rtps::GuidPrefix_t discovery_server_prefix(std::uint32_t domain_id) {
  eprosima::fastrtps::rtps::GuidPrefix_t prefix;
  std::istringstream(eprosima::fastdds::rtps::DEFAULT_ROS2_SERVER_GUIDPREFIX) >> prefix;
  prefix.value[2] = static_cast<eprosima::fastrtps::rtps::octet>(domain_id);
  return prefix;
}

void set_loopback_discovery_server(fdds::DomainParticipantQos& qos, const TransportOptions& o) {
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  auto& builtin = qos.wire_protocol().builtin;
  auto& dc = builtin.discovery_config;
  const Locator_t server_locator = udpv4_locator("127.0.0.1", discovery_server_port(o.domain_id));
  builtin.initialPeersList.clear();
  if (o.host_discovery_server) {
    dc.discoveryProtocol = DiscoveryProtocol_t::SERVER;
    qos.wire_protocol().prefix = discovery_server_prefix(o.domain_id);
    builtin.metatrafficUnicastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.push_back(server_locator);
  } else {
    dc.discoveryProtocol = DiscoveryProtocol_t::CLIENT;
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    server.guidPrefix = discovery_server_prefix(o.domain_id);
    server.metatrafficUnicastLocatorList.push_back(server_locator);
    dc.m_DiscoveryServers.clear();
    dc.m_DiscoveryServers.push_back(server);
  }
}

void set_discovery_timing(fdds::DomainParticipantQos& qos) {
  auto& dc = qos.wire_protocol().builtin.discovery_config;
  dc.leaseDuration = Duration_t(kParticipantLeaseS);
  dc.leaseDuration_announcementperiod = Duration_t(kParticipantAnnouncementS);
}

fdds::DomainParticipantQos loopback_qos(const TransportOptions& o) {
  fdds::DomainParticipantQos qos;  // library defaults, NOT the factory default (env/XML)
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();

  auto udp = std::make_shared<frtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {"127.0.0.1"};
  udp->maxInitialPeersRange = o.max_participants_per_host;
  udp->sendBufferSize = o.socket_buffer_bytes;
  udp->receiveBufferSize = o.socket_buffer_bytes;
  qos.transport().user_transports.push_back(udp);

  auto& builtin = qos.wire_protocol().builtin;
  // Discovery (metatraffic) only unicast on 127.0.0.1: this also disables the multicast
  // announcements to 239.255.0.1.
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(udpv4_locator("127.0.0.1"));
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(udpv4_locator("127.0.0.1"));
  qos.wire_protocol().default_multicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.clear();

  if (o.shared_memory) {
    auto shm = std::make_shared<frtps::SharedMemTransportDescriptor>();
    shm->maxInitialPeersRange = o.max_participants_per_host;
    qos.transport().user_transports.push_back(shm);
    // User data: leave the default unicast list empty so Fast DDS creates one locator per
    // transport (SHM + UDPv4 on the whitelisted 127.0.0.1) and prefers SHM on this host.
  } else {
    qos.wire_protocol().default_unicast_locator_list.push_back(udpv4_locator("127.0.0.1"));
  }
  if (o.discovery == Discovery::kServer) set_loopback_discovery_server(qos, o);
  set_discovery_timing(qos);
  return qos;
}

fdds::DomainParticipantQos interface_qos(const TransportOptions& o) {
  fdds::DomainParticipantQos qos;
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();
  auto udp = std::make_shared<frtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {o.interface_address};
  udp->maxInitialPeersRange = o.max_participants_per_host;
  const std::uint32_t buffer =
      o.socket_buffer_bytes != 0 ? o.socket_buffer_bytes : kInterfaceSocketBufferBytes;
  udp->sendBufferSize = buffer;
  udp->receiveBufferSize = buffer;
  udp->non_blocking_send = true;  // a full socket is a lost datagram, never a stalled write
  qos.transport().user_transports.push_back(udp);
  // Locators: Fast DDS defaults, restricted by the whitelist to that interface (unicast on
  // its address; discovery multicast 239.255.0.1 sent out of that interface only).
  auto& builtin = qos.wire_protocol().builtin;
  builtin.initialPeersList.clear();
  for (const auto& p : o.peers) builtin.initialPeersList.push_back(udpv4_locator(p));
  set_discovery_timing(qos);
  return qos;
}

fdds::DomainParticipantQos xml_qos(const TransportOptions& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(o.profile_file, ec)) {
    throw TransportError("DDS XML profile file '" + o.profile_file +
                         "' does not exist or is not a regular file");
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(o.profile_file) != ReturnCode_t::RETCODE_OK) {
    throw TransportError("DDS XML profile file '" + o.profile_file +
                         "' could not be parsed (see the Fast DDS error log above)");
  }
  fdds::DomainParticipantQos qos;
  if (!o.profile_name.empty()) {
    if (factory->get_participant_qos_from_profile(o.profile_name, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw TransportError("DDS XML profile file '" + o.profile_file +
                           "' has no participant profile named '" + o.profile_name + "'");
    }
  } else {
    // load_XML_profiles_file() resets the factory default to the file's
    // is_default_profile="true" participant profile (library defaults if there is none).
    factory->get_default_participant_qos(qos);
  }
  return qos;
}

}  // namespace

void ParticipantDeleter::operator()(fdds::DomainParticipant* participant) const noexcept {
  if (participant == nullptr) return;
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
}

std::vector<std::string> every_interface_problems(const fdds::DomainParticipantQos& qos) {
  std::vector<std::string> problems;
  if (qos.transport().use_builtin_transports) {
    problems.emplace_back(
        "builtin transports are enabled (UDPv4 on every interface, multicast discovery to "
        "239.255.0.1)");
  }
  const auto& transports = qos.transport().user_transports;
  for (std::size_t i = 0; i < transports.size(); ++i) {
    check_descriptor(transports[i].get(), "user transport #" + std::to_string(i), problems);
  }
  return problems;
}

std::vector<std::string> loopback_problems(const fdds::DomainParticipantQos& qos) {
  std::vector<std::string> problems = every_interface_problems(qos);
  for (const auto& t : qos.transport().user_transports) {
    const frtps::TransportDescriptorInterface* d = t.get();
    while (const auto* chain = dynamic_cast<const frtps::ChainingTransportDescriptor*>(d)) {
      d = chain->low_level_descriptor.get();
    }
    if (const auto* sock = dynamic_cast<const frtps::SocketTransportDescriptor*>(d)) {
      for (const auto& entry : sock->interfaceWhiteList) {
        if (!is_wildcard(entry) && !is_loopback_ipv4(entry) && entry != "::1") {
          problems.push_back("interface whitelist entry '" + entry + "' is not loopback");
        }
      }
    }
  }
  const auto& wp = qos.wire_protocol();
  const auto& b = wp.builtin;
  if (b.metatrafficUnicastLocatorList.empty()) {
    problems.emplace_back(
        "no metatraffic unicast locator: Fast DDS then announces discovery by multicast");
  }
  check_locators(b.metatrafficUnicastLocatorList, "metatraffic unicast", false, problems);
  check_locators(b.metatrafficMulticastLocatorList, "metatraffic multicast", false, problems);
  check_locators(b.initialPeersList, "initial peers", false, problems);
  check_locators(wp.default_unicast_locator_list, "default unicast", false, problems);
  check_locators(wp.default_multicast_locator_list, "default multicast", false, problems);
  for (const auto& server : b.discovery_config.m_DiscoveryServers) {
    check_locators(server.metatrafficUnicastLocatorList, "discovery server", false, problems);
    check_locators(server.metatrafficMulticastLocatorList, "discovery server", false, problems);
  }
  return problems;
}

void require_not_every_interface(const fdds::DomainParticipantQos& qos) {
  const auto problems = every_interface_problems(qos);
  if (!problems.empty()) {
    throw TransportError(
        "refusing to create a DDS participant that would use every network interface: " +
        join(problems, "; ") +
        ". Use the default loopback mode, --dds-interface IP, or an XML profile that disables "
        "builtin transports and whitelists interfaces.");
  }
}

fdds::DomainParticipantQos make_participant_qos(std::string_view name,
                                                const TransportOptions& options) {
  validate(options);
  if (has_names(options)) {
    throw TransportError("DDS participant '" + std::string(name) + "': the names in " +
                         describe(options) + " must be resolved first (create_participant "
                         "does: peer_resolution.hpp)");
  }
  check_discovery_server_env(options);
  fdds::DomainParticipantQos qos;
  switch (options.mode) {
    case TransportMode::kLoopback:
      qos = loopback_qos(options);
      break;
    case TransportMode::kInterface:
      qos = interface_qos(options);
      break;
    case TransportMode::kXmlProfile:
      qos = xml_qos(options);
      break;
  }
  qos.name(std::string(name));
  require_not_every_interface(qos);
  if (options.mode == TransportMode::kLoopback) {
    const auto problems = loopback_problems(qos);
    if (!problems.empty()) {  // a bug here, never the user's input
      throw TransportError("internal error: loopback QoS is not loopback-only: " +
                           join(problems, "; "));
    }
  }
  return qos;
}

ParticipantPtr create_participant(std::string_view name, const TransportOptions& given) {
  TransportOptions options = given;
  if (has_names(given)) {  // --dds-peer NAME, --dds-interface CIDR
    RetryPolicy policy;
    policy.timeout_s = given.name_timeout_s;
    ResolveEnv env;
    env.on_wait = [name, &policy](const std::vector<std::string>& open) {
      spdlog::info("{}: waiting up to {} s for DDS names to resolve: {}", name, policy.timeout_s,
                   join(open, ", "));
    };
    options = resolve_names(given, policy, env);
    spdlog::info("{}: DDS names resolved: {}", name, describe(options));
  }
  const auto qos = make_participant_qos(name, options);
  auto* p = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(options.domain_id), qos);
  if (p == nullptr) {
    throw TransportError("Fast DDS could not create participant '" + std::string(name) +
                         "' on domain " + std::to_string(options.domain_id) + " (" +
                         describe(options) + "); see the Fast DDS error log");
  }
  return ParticipantPtr(p);
}

}  // namespace swarm::middleware
