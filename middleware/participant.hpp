#pragma once
// DomainParticipant creation for every dds-swarm process, with the network it may use made
// explicit. The default is LOOPBACK ONLY: a participant created here never sends a packet
// off 127.0.0.1 unless the caller asks for a real interface or an XML profile, and even an
// XML profile is refused if it would fall back to Fast DDS's "every interface" defaults.
//
// Why (docs FASTDDS_NOTES.md "Safety first"): left at its defaults a Fast DDS 2.9
// participant uses the builtin UDPv4 transport on every interface and multicasts discovery
// to 239.255.0.1 out of the real network card. Loopback-only needs ALL of: builtin
// transports off; a UDPv4 transport whitelisted to 127.0.0.1; a metatraffic unicast locator
// on 127.0.0.1 (also stops the multicast announcements); initial peers on 127.0.0.1 with a
// peer range >= the number of participants on the host.
//
// Modes
//   kLoopback  (default) UDPv4 whitelisted to 127.0.0.1, metatraffic + user-data unicast
//              locators on 127.0.0.1, unicast initial peers 127.0.0.1 over
//              max_participants_per_host participant ids, no multicast at all (a datagram to
//              127.0.0.1 cannot leave the host, whatever else is misconfigured). Optionally
//              + SHM (shared_memory; off by default: measured here it changed neither
//              discovery time nor idle cost, and it leaves fastrtps_port* files in /dev/shm,
//              even after clean exits, that `fastdds shm clean` did not remove).
//
// Measured on the 2-vCPU dev machine (loaded), under netsandbox, one participant per
// process started back to back: all matched N = 10 in 0.7-1.5 s, N = 30 in 3.5-5.2 s,
// N = 60 in 31 s from the first fork (16-43 s for `swarm run`; N = 100 did not finish, see
// README "Known limits"). Discovery::kServer is the alternative (measured: no faster overall
// on one 2-core host, the server being the sim).
//   kInterface UDPv4 whitelisted to exactly interface_address (one real NIC, IPv4). Discovery
//              by multicast on that interface, or unicast to `peers` if given.
//   kXmlProfile loads profile_file (must exist and parse) and uses profile_name (or the
//              file's is_default_profile participant profile); then refuses to start if the
//              QoS still uses builtin transports / a transport without interface whitelist.
//
// Environment: ROS_DISCOVERY_SERVER silently turns a SIMPLE-discovery participant of Fast DDS
// 2.9 into a discovery-server client; it is accepted in loopback mode only when every server
// is on 127.x.x.x / localhost. FASTRTPS_DEFAULT_PROFILES_FILE does not affect loopback or
// interface mode (their QoS is built from scratch, not from the factory default).
// FASTDDS_BUILTIN_TRANSPORTS does not exist in 2.9.

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace CLI {
class App;
}

namespace swarm::middleware {

enum class TransportMode { kLoopback, kInterface, kXmlProfile };

/// How loopback participants find each other.
///   kSimple  RTPS simple discovery: every participant announces itself to every port of the
///            initial-peer range and exchanges its endpoints with every other participant
///            (N^2 reliable discovery sessions).
///   kServer  a Fast DDS discovery server on 127.0.0.1:discovery_server_port(domain), hosted
///            by the participant created with host_discovery_server (swarm-sim); every other
///            participant is its client and exchanges discovery data with it only.
enum class Discovery { kSimple, kServer };

/// "simple" | "server".
std::string_view to_string(Discovery discovery);
/// Inverse of to_string(Discovery); throws TransportError naming `text` otherwise.
Discovery parse_discovery(std::string_view text);

/// "loopback" | "interface" | "xml-profile".
std::string_view to_string(TransportMode mode);

struct TransportOptions {
  std::uint32_t domain_id = 0;  ///< DDS domain id, 0..231 (ports 7400 + 250 * domain + ...)
  TransportMode mode = TransportMode::kLoopback;
  /// kInterface: IPv4 address (dotted quad) of the one interface to use.
  std::string interface_address;
  /// kInterface: optional unicast initial peers (IPv4). Empty = multicast discovery on the
  /// interface. Each peer is probed over max_participants_per_host participant ids.
  std::vector<std::string> peers;
  /// kXmlProfile: path of the Fast DDS XML profiles file.
  std::string profile_file;
  /// kXmlProfile: participant profile name in that file; empty = its is_default_profile one.
  std::string profile_name;
  /// Initial-peer range (Fast DDS maxInitialPeersRange, default 4 there!): must be >= the
  /// number of participants on one host or the later ones are never discovered. At most
  /// 120: participant id 120 would use the well-known ports of domain_id + 1.
  std::uint32_t max_participants_per_host = 120;
  /// kLoopback only: add the shared-memory transport next to UDPv4 on 127.0.0.1. A SIGKILLed
  /// SHM participant leaves files in /dev/shm (`fastdds shm clean`).
  bool shared_memory = false;
  /// UDPv4 socket send and receive buffer size [bytes]; 0 = the OS default
  /// (net.core.rmem_default / wmem_default, 208 KiB on Debian). The kernel caps a request at
  /// net.core.rmem_max / wmem_max. Not applied in XML mode (the profile says).
  std::uint32_t socket_buffer_bytes = 0;
  /// kLoopback only: discovery protocol (see Discovery).
  Discovery discovery = Discovery::kSimple;
  /// Discovery::kServer: this participant IS the discovery server (exactly one per domain:
  /// swarm-sim sets it); all others are clients. Ignored with kSimple.
  bool host_discovery_server = false;
};

/// UDP port of the loopback discovery server of `domain_id`: 7400 + 250 * domain, the
/// domain's discovery-multicast port, which loopback mode never binds (it uses no multicast).
std::uint16_t discovery_server_port(std::uint32_t domain_id);

/// Every error of this module (bad option, missing/invalid profile, unsafe QoS, creation).
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// delete_contained_entities() then delete_participant() (the only safe order in 2.9).
struct ParticipantDeleter {
  void operator()(eprosima::fastdds::dds::DomainParticipant* participant) const noexcept;
};
using ParticipantPtr = std::unique_ptr<eprosima::fastdds::dds::DomainParticipant,
                                       ParticipantDeleter>;

/// Discovery / liveliness timing of the participants built here (not applied to XML mode).
/// Participant lease only governs when a dead participant's endpoints are unmatched and its
/// resources freed; fast death detection is the per-writer liveliness of topics.hpp. Longer
/// than Fast DDS's 5 s / 1 s: each announcement goes to every probed port (120 datagrams), and
/// announcements dropped in a 100-participant discovery storm expired LIVING participants,
/// which then had to be discovered all over again (measured: one agent never found in 300 s).
inline constexpr double kParticipantLeaseS = 30.0;         ///< [s]
inline constexpr double kParticipantAnnouncementS = 3.0;   ///< [s]

/// Builds (and validates) the participant QoS for `options`; no participant is created.
/// kXmlProfile loads the file into the DomainParticipantFactory (a side effect).
/// Throws TransportError on invalid options or an unsafe result.
eprosima::fastdds::dds::DomainParticipantQos make_participant_qos(
    std::string_view name, const TransportOptions& options);

/// make_participant_qos + DomainParticipantFactory::create_participant. Never returns null:
/// throws TransportError (with the reason) instead.
ParticipantPtr create_participant(std::string_view name, const TransportOptions& options);

/// Reasons why `qos` would use EVERY network interface (empty = none): builtin transports
/// on, a socket transport (UDP/TCP, also under a chaining transport) with an empty or
/// wildcard interface whitelist, or a transport type this check does not know.
std::vector<std::string> every_interface_problems(
    const eprosima::fastdds::dds::DomainParticipantQos& qos);

/// Stricter: reasons why `qos` could send anything off loopback (empty = loopback only):
/// every_interface_problems plus any whitelist entry, locator or initial peer that is not
/// 127.x.x.x, any multicast locator, or an empty metatraffic unicast locator list (which
/// makes Fast DDS announce by multicast).
std::vector<std::string> loopback_problems(
    const eprosima::fastdds::dds::DomainParticipantQos& qos);

/// Throws TransportError listing every_interface_problems(qos), if any.
void require_not_every_interface(const eprosima::fastdds::dds::DomainParticipantQos& qos);

/// Adds --domain, --dds-interface IP, --dds-peer IP (repeatable), --dds-profile FILE,
/// --dds-profile-name NAME, --dds-shm, --dds-max-participants N to `app`; parsing sets
/// `options` (mode follows from --dds-interface / --dds-profile, which exclude each other).
/// `options` must outlive app.parse().
void add_transport_options(CLI::App& app, TransportOptions& options);

/// Minimal parser without CLI11: consumes the options above from `args` (leaving the
/// rest, in order) and returns the result. Throws TransportError on a bad value.
TransportOptions parse_transport_args(std::vector<std::string>& args);

/// One line for logs, e.g. "domain 7, loopback (UDPv4 127.0.0.1, 120 peers)".
std::string describe(const TransportOptions& options);

/// The UDP ports participants of `options` bind in loopback mode: from 7400 + 250 * domain
/// (the discovery server's) to the user-unicast port of participant id
/// max_participants_per_host - 1.
struct PortSpan {
  std::uint32_t first = 0, last = 0;
};
PortSpan participant_port_span(const TransportOptions& options);

/// A warning (std::nullopt if none) when participant_port_span(options) overlaps the host's
/// ephemeral port range, read from `range_file` (Linux: two numbers, e.g. "32768 60999").
/// Why: every process's outgoing sockets (Fast DDS's own send socket included) take random
/// ports from that range; one that takes a participant's well-known port makes that
/// participant lose a locator — seen on domain 179: one agent of 100 got no user-data port,
/// was discovered but never received a sample, and the run failed after its join timeout.
/// With Linux's default range, domains 0..100 and 215..231 are clear of it. An unreadable
/// file gives no warning.
std::optional<std::string> ephemeral_port_warning(
    const TransportOptions& options,
    const std::string& range_file = "/proc/sys/net/ipv4/ip_local_port_range");

}  // namespace swarm::middleware
