#include "middleware/transport_cli.hpp"

#include <string>

namespace swarm::middleware {

namespace {

// --dds-interface: an IPv4 address or an IPv4 subnet (the one local address inside it).
const CLI::Validator kInterfaceArg(
    [](std::string& v) {
      std::uint32_t net = 0;
      int prefix = 0;
      if (parse_ipv4_cidr(v, net, prefix) && prefix > 0) return std::string();
      return CLI::ValidIPV4(v);
    },
    "IPV4|CIDR");

// --dds-peer: an IPv4 address or a host/service name (resolved at start).
const CLI::Validator kPeerArg(
    [](std::string& v) {
      if (CLI::ValidIPV4(v).empty() || is_host_name(v)) return std::string();
      return "'" + v + "' is neither an IPv4 address nor a host name";
    },
    "IPV4|NAME");

}  // namespace

CLI::Option* add_domain_option(CLI::App& app, TransportOptions& options) {
  return app
      .add_option("--domain", options.domain_id,
                  "DDS domain id, 0.." + std::to_string(kMaxDomainId) + " (default 0)")
      ->check(CLI::Range(0u, kMaxDomainId));
}

std::vector<CLI::Option*> add_transport_options(CLI::App& app, TransportOptions& options) {
  auto* domain = add_domain_option(app, options);
  auto* iface = app.add_option_function<std::string>(
                       "--dds-interface",
                       [&options](const std::string& ip) {
                         options.mode = TransportMode::kInterface;
                         options.interface_address = ip;
                       },
                       "Use the real network interface with this IPv4 address, or the one "
                       "local address inside this IPv4 subnet (a.b.c.d/p) (default: loopback only)")
                    ->check(kInterfaceArg);
  auto* profile = app.add_option_function<std::string>(
                         "--dds-profile",
                         [&options](const std::string& file) {
                           options.mode = TransportMode::kXmlProfile;
                           options.profile_file = file;
                         },
                         "Fast DDS XML profiles file (must disable builtin transports / "
                         "whitelist interfaces)")
                      ->check(CLI::ExistingFile)
                      ->excludes(iface);
  auto* profile_name =
      app.add_option("--dds-profile-name", options.profile_name,
                     "Participant profile in --dds-profile (default: its default profile)")
          ->needs(profile);
  auto* peer = app.add_option("--dds-peer", options.peers,
                              "Unicast discovery peer: IPv4 address or host/service name, "
                              "resolved at start and retried until --join-timeout (with "
                              "--dds-interface; repeatable)")
                   ->check(kPeerArg)
                   ->needs(iface);
  auto* shm = app.add_flag("--dds-shm", options.shared_memory,
                           "Loopback mode: add the shared-memory transport")
                  ->excludes(iface)
                  ->excludes(profile);
  auto* max_participants =
      app.add_option("--dds-max-participants", options.max_participants_per_host,
                     "Participants per host probed by unicast discovery (1.." +
                         std::to_string(kMaxParticipantsPerHost) + ")")
          ->check(CLI::Range(1u, kMaxParticipantsPerHost));
  auto* discovery =
      app.add_option_function<std::string>(
             "--dds-discovery",
             [&options](const std::string& v) { options.discovery = parse_discovery(v); },
             "Loopback discovery: simple (every participant with every other) or server "
             "(through the discovery server hosted by swarm-sim)")
          ->check(CLI::IsMember({"simple", "server"}))
          ->excludes(iface)
          ->excludes(profile);
  auto* socket_buffer = app.add_option("--dds-socket-buffer", options.socket_buffer_bytes,
                                       "UDP socket send/receive buffer [bytes] (0 = OS default; "
                                       "capped by net.core.rmem_max)");
  return {domain,           iface,     profile,      profile_name, peer, shm,
          max_participants, discovery, socket_buffer};
}

}  // namespace swarm::middleware
