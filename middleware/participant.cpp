#include "middleware/participant.hpp"

#include <arpa/inet.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <utility>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/transport/SocketTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace swarm::middleware {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorList_t;

namespace {

// Fast DDS well-known ports: 7400 + 250 * domain + 10 + 2 * participant_id (metatraffic
// unicast) / + 11 + 2 * id (user unicast). Participant ids >= 120 land on the port block of
// domain + 1 and their initial-peer probes reach that domain's participants.
constexpr std::uint32_t kMaxPeerRange = 120;
// Fast DDS accepts 232, but 7400 + 250 * 232 + 11 + 2 * 119 > 65535: with the full peer range
// the probed ports of domain 232 do not exist.
constexpr std::uint32_t kMaxDomainId = 231;

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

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

void validate_options(const TransportOptions& o) {
  if (o.domain_id > kMaxDomainId) {
    throw TransportError("DDS domain id " + std::to_string(o.domain_id) + " out of range 0.." +
                         std::to_string(kMaxDomainId));
  }
  // The highest user-unicast port probed, 7400 + 250 d + 11 + 2 (range - 1), must be a port.
  if (7400u + 250u * o.domain_id + 11u + 2u * (o.max_participants_per_host - 1u) > 65535u &&
      o.max_participants_per_host >= 1) {
    throw TransportError("DDS domain " + std::to_string(o.domain_id) + " with " +
                         std::to_string(o.max_participants_per_host) +
                         " participants per host exceeds UDP port 65535; use a lower domain id");
  }
  if (o.max_participants_per_host < 1 || o.max_participants_per_host > kMaxPeerRange) {
    throw TransportError(
        "max participants per host " + std::to_string(o.max_participants_per_host) +
        " out of range 1.." + std::to_string(kMaxPeerRange) +
        " (participant ids >= 120 use the next domain's ports; for more participants per host "
        "use a Fast DDS discovery server through an XML profile)");
  }
  if (o.discovery == Discovery::kServer && o.mode != TransportMode::kLoopback) {
    throw TransportError("--dds-discovery server is a loopback-mode option (with an interface or "
                         "an XML profile, configure a discovery server in the profile)");
  }
  switch (o.mode) {
    case TransportMode::kLoopback:
      if (!o.interface_address.empty() || !o.profile_file.empty() || !o.peers.empty()) {
        throw TransportError(
            "loopback mode takes no interface address, peers or profile file");
      }
      break;
    case TransportMode::kInterface:
      if (!is_ipv4(o.interface_address) || is_wildcard(o.interface_address) ||
          o.interface_address == "0.0.0.0") {
        throw TransportError("--dds-interface needs the IPv4 address of one interface, got '" +
                             o.interface_address + "'");
      }
      for (const auto& p : o.peers) {
        if (!is_ipv4(p)) throw TransportError("--dds-peer needs an IPv4 address, got '" + p + "'");
      }
      if (o.shared_memory) throw TransportError("shared memory is a loopback-mode option");
      break;
    case TransportMode::kXmlProfile:
      if (o.profile_file.empty()) throw TransportError("XML profile mode needs a profile file");
      if (o.shared_memory || !o.peers.empty() || !o.interface_address.empty()) {
        throw TransportError("XML profile mode takes its transports from the profile only");
      }
      break;
  }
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
  udp->sendBufferSize = o.socket_buffer_bytes;
  udp->receiveBufferSize = o.socket_buffer_bytes;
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

std::string_view to_string(Discovery discovery) {
  return discovery == Discovery::kServer ? "server" : "simple";
}

Discovery parse_discovery(std::string_view text) {
  if (text == "simple") return Discovery::kSimple;
  if (text == "server") return Discovery::kServer;
  throw TransportError("DDS discovery must be 'simple' or 'server', got '" + std::string(text) +
                       "'");
}

std::uint16_t discovery_server_port(std::uint32_t domain_id) {
  return static_cast<std::uint16_t>(7400u + 250u * domain_id);
}

std::string_view to_string(TransportMode mode) {
  switch (mode) {
    case TransportMode::kLoopback:
      return "loopback";
    case TransportMode::kInterface:
      return "interface";
    case TransportMode::kXmlProfile:
      return "xml-profile";
  }
  return "?";
}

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
  validate_options(options);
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

ParticipantPtr create_participant(std::string_view name, const TransportOptions& options) {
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

void add_transport_options(CLI::App& app, TransportOptions& options) {
  app.add_option("--domain", options.domain_id, "DDS domain id (0..231)")
      ->check(CLI::Range(0u, kMaxDomainId));
  auto* iface = app.add_option_function<std::string>(
      "--dds-interface",
      [&options](const std::string& ip) {
        options.mode = TransportMode::kInterface;
        options.interface_address = ip;
      },
      "Use the real network interface with this IPv4 address (default: loopback only)");
  auto* profile = app.add_option_function<std::string>(
      "--dds-profile",
      [&options](const std::string& file) {
        options.mode = TransportMode::kXmlProfile;
        options.profile_file = file;
      },
      "Fast DDS XML profiles file (must disable builtin transports / whitelist interfaces)");
  iface->excludes(profile);
  app.add_option("--dds-profile-name", options.profile_name,
                 "Participant profile in --dds-profile (default: its default profile)")
      ->needs(profile);
  app.add_option("--dds-peer", options.peers,
                 "Unicast discovery peer IPv4 address (with --dds-interface; repeatable)")
      ->needs(iface);
  app.add_flag("--dds-shm", options.shared_memory,
               "Loopback mode: add the shared-memory transport")
      ->excludes(iface)
      ->excludes(profile);
  app.add_option("--dds-max-participants", options.max_participants_per_host,
                 "Participants per host probed by unicast discovery (1..120)")
      ->check(CLI::Range(1u, kMaxPeerRange));
  app.add_option_function<std::string>(
         "--dds-discovery",
         [&options](const std::string& v) { options.discovery = parse_discovery(v); },
         "Loopback discovery: simple (every participant with every other) or server "
         "(through the discovery server hosted by swarm-sim)")
      ->check(CLI::IsMember({"simple", "server"}))
      ->excludes(iface)
      ->excludes(profile);
  app.add_option("--dds-socket-buffer", options.socket_buffer_bytes,
                 "UDP socket send/receive buffer [bytes] (0 = OS default; capped by "
                 "net.core.rmem_max)");
}

TransportOptions parse_transport_args(std::vector<std::string>& args) {
  TransportOptions o;
  std::vector<std::string> rest;
  auto to_uint = [](const std::string& flag, const std::string& v) {
    try {
      std::size_t pos = 0;
      const unsigned long n = std::stoul(v, &pos);
      if (pos != v.size() || v.empty() || v[0] == '-') throw std::invalid_argument(v);
      return static_cast<std::uint32_t>(n);
    } catch (const std::exception&) {
      throw TransportError(flag + " needs a non-negative integer, got '" + v + "'");
    }
  };
  bool have_iface = false, have_profile = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string flag = args[i];
    std::optional<std::string> inline_value;
    if (const auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
      inline_value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
    }
    auto value = [&]() -> std::string {
      if (inline_value) return *inline_value;
      if (i + 1 >= args.size()) throw TransportError(flag + " needs a value");
      return args[++i];
    };
    if (flag == "--domain") {
      o.domain_id = to_uint(flag, value());
    } else if (flag == "--dds-interface") {
      o.interface_address = value();
      have_iface = true;
    } else if (flag == "--dds-peer") {
      o.peers.push_back(value());
    } else if (flag == "--dds-profile") {
      o.profile_file = value();
      have_profile = true;
    } else if (flag == "--dds-profile-name") {
      o.profile_name = value();
    } else if (flag == "--dds-shm" && !inline_value) {
      o.shared_memory = true;
    } else if (flag == "--dds-max-participants") {
      o.max_participants_per_host = to_uint(flag, value());
    } else if (flag == "--dds-discovery") {
      o.discovery = parse_discovery(value());
    } else if (flag == "--dds-socket-buffer") {
      o.socket_buffer_bytes = to_uint(flag, value());
    } else {
      rest.push_back(args[i]);
    }
  }
  if (have_iface && have_profile) {
    throw TransportError("--dds-interface and --dds-profile exclude each other");
  }
  if (have_iface) o.mode = TransportMode::kInterface;
  if (have_profile) o.mode = TransportMode::kXmlProfile;
  if (!o.profile_name.empty() && !have_profile) {
    throw TransportError("--dds-profile-name needs --dds-profile");
  }
  if (!o.peers.empty() && !have_iface) throw TransportError("--dds-peer needs --dds-interface");
  validate_options(o);
  args = std::move(rest);
  return o;
}

std::string describe(const TransportOptions& o) {
  std::string s = "domain " + std::to_string(o.domain_id) + ", " + std::string(to_string(o.mode));
  switch (o.mode) {
    case TransportMode::kLoopback:
      s += std::string(" (UDPv4 127.0.0.1") + (o.shared_memory ? " + SHM" : "") + ", ";
      if (o.discovery == Discovery::kServer) {
        s += std::string(o.host_discovery_server ? "discovery server" : "client of the discovery server") +
             " on port " + std::to_string(discovery_server_port(o.domain_id)) + ")";
      } else {
        s += std::to_string(o.max_participants_per_host) + " peers)";
      }
      break;
    case TransportMode::kInterface:
      s += " (UDPv4 " + o.interface_address +
           (o.peers.empty() ? ", multicast discovery)" : ", peers " + join(o.peers, ",") + ")");
      break;
    case TransportMode::kXmlProfile:
      s += " (" + o.profile_file + (o.profile_name.empty() ? "" : ":" + o.profile_name) + ")";
      break;
  }
  return s;
}

PortSpan participant_port_span(const TransportOptions& o) {
  const std::uint32_t base = 7400u + 250u * o.domain_id;
  return {base, base + 11u + 2u * (std::max(o.max_participants_per_host, 1u) - 1u)};
}

std::optional<std::string> ephemeral_port_warning(const TransportOptions& o,
                                                  const std::string& range_file) {
  if (o.mode != TransportMode::kLoopback) return std::nullopt;  // not our port plan
  std::ifstream in(range_file);
  long low = 0, high = 0;
  if (!(in >> low >> high) || low < 1 || high < low) return std::nullopt;
  const PortSpan span = participant_port_span(o);
  if (static_cast<long>(span.last) < low || static_cast<long>(span.first) > high) return std::nullopt;
  return "DDS domain " + std::to_string(o.domain_id) + " uses UDP ports " +
         std::to_string(span.first) + "-" + std::to_string(span.last) +
         ", inside this host's ephemeral port range " + std::to_string(low) + "-" +
         std::to_string(high) + " (" + range_file +
         "): any outgoing socket may take one of them and leave a participant without it "
         "(it then never receives data); prefer a domain whose ports lie outside it (with "
         "Linux's default range: 0..100 or 215..231)";
}

}  // namespace swarm::middleware
