#pragma once
// Which network a dds-swarm participant may use, as plain options (no Fast DDS here): set by
// the command line (transport_cli.hpp), forwarded to child processes (to_args), turned into a
// participant QoS by participant.hpp. The default is LOOPBACK ONLY (docs/network.md).

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::middleware {

/// Highest DDS domain id: with the full peer range, domain 232's probed ports exceed 65535.
inline constexpr std::uint32_t kMaxDomainId = 231;
/// Highest initial-peer range: participant id 120 would use the ports of domain_id + 1.
inline constexpr std::uint32_t kMaxParticipantsPerHost = 120;

/// kLoopback: UDPv4 on 127.0.0.1 only, unicast discovery, no multicast (+ SHM if asked).
/// kInterface: UDPv4 on exactly one real IPv4 interface. kXmlProfile: a Fast DDS XML profile,
/// refused if it would use every interface.
enum class TransportMode { kLoopback, kInterface, kXmlProfile };

/// How loopback participants find each other: kSimple, every participant with every other;
/// kServer, through the discovery server on 127.0.0.1:discovery_server_port(domain) hosted by
/// the participant with host_discovery_server (swarm-sim).
enum class Discovery { kSimple, kServer };

/// Every error of the transport (bad option, missing/invalid profile, unsafe QoS, creation).
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "loopback" | "interface" | "xml-profile".
std::string_view to_string(TransportMode mode);
/// Inverse of to_string(TransportMode); throws TransportError naming `text` otherwise.
TransportMode parse_transport_mode(std::string_view text);
/// "simple" | "server".
std::string_view to_string(Discovery discovery);
/// Inverse of to_string(Discovery); throws TransportError naming `text` otherwise.
Discovery parse_discovery(std::string_view text);

struct TransportOptions {
  std::uint32_t domain_id = 0;  ///< DDS domain id, 0..kMaxDomainId
  TransportMode mode = TransportMode::kLoopback;
  /// kInterface: IPv4 address of the one interface, or an IPv4 subnet "a.b.c.d/p" meaning
  /// the one local address inside it (resolved at start: peer_resolution.hpp).
  std::string interface_address;
  /// kInterface: unicast initial peers, IPv4 addresses or host/service names (resolved at
  /// start: peer_resolution.hpp); empty = multicast discovery on the interface.
  std::vector<std::string> peers;
  std::string profile_file;        ///< kXmlProfile: Fast DDS XML profiles file
  std::string profile_name;        ///< kXmlProfile: participant profile; empty = the default one
  /// Initial-peer range: >= the participants on one host (later ones are never discovered
  /// otherwise), 1..kMaxParticipantsPerHost.
  std::uint32_t max_participants_per_host = kMaxParticipantsPerHost;
  bool shared_memory = false;      ///< kLoopback: add the shared-memory transport
  /// [bytes] UDPv4 socket send and receive buffers; 0 = the OS default. Not in XML mode.
  std::uint32_t socket_buffer_bytes = 0;
  Discovery discovery = Discovery::kSimple;  ///< kLoopback only
  /// Discovery::kServer: this participant IS the server (swarm-sim sets it; no flag).
  bool host_discovery_server = false;
  /// [s] how long create_participant retries names that do not resolve yet (no flag:
  /// swarm-sim and swarm-agent set their --join-timeout).
  double name_timeout_s = 30.0;

  /// The command-line flags (transport_cli.hpp) that give these options, "--domain N" first;
  /// options at their default are left out. host_discovery_server and name_timeout_s have no
  /// flag (not included).
  std::vector<std::string> to_args() const;
};

/// Throws TransportError if `options` are inconsistent or out of range (the domain's ports,
/// the peer range, mode-specific fields, addresses that are not IPv4).
void validate(const TransportOptions& options);

/// True if `text` is a syntactically valid host or service name for --dds-peer: 1..253
/// characters of dot-separated labels (1..63 of letters, digits, '-' and '_', not starting or
/// ending with '-'), an optional final '.', not all-numeric (a malformed IPv4 address).
bool is_host_name(std::string_view text);

/// IPv4 CIDR "a.b.c.d/p" (p 0..32) -> network (host order; host bits must be 0) and prefix.
/// False if `text` is not one.
bool parse_ipv4_cidr(std::string_view text, std::uint32_t& network, int& prefix);

/// One line for logs, e.g. "domain 7, loopback (UDPv4 127.0.0.1, 120 peers)".
std::string describe(const TransportOptions& options);

/// UDP port of the loopback discovery server of `domain_id`: 7400 + 250 * domain.
std::uint16_t discovery_server_port(std::uint32_t domain_id);

/// The UDP ports loopback participants of `options` bind: 7400 + 250 * domain (the discovery
/// server's) to the user-unicast port of participant id max_participants_per_host - 1.
struct PortSpan {
  std::uint32_t first = 0, last = 0;
};
PortSpan participant_port_span(const TransportOptions& options);

/// A warning (std::nullopt if none, or if `range_file` is unreadable, or not loopback mode)
/// when participant_port_span(options) overlaps the host's ephemeral port range, read from
/// `range_file` (two numbers, e.g. "32768 60999"): an outgoing socket may take a participant's
/// port (docs/network.md "Ports").
std::optional<std::string> ephemeral_port_warning(
    const TransportOptions& options,
    const std::string& range_file = "/proc/sys/net/ipv4/ip_local_port_range");

}  // namespace swarm::middleware
