#pragma once
// Names in the interface-mode transport options, resolved by the process itself before its
// participant is created (docs/network.md "Peers by name"):
//   --dds-peer NAME      a host or service name (`uav-3`, `tasks.uav-3`, `host-a.local`):
//                        every IPv4 address getaddrinfo gives for it becomes an initial peer;
//   --dds-interface CIDR the one local IPv4 address inside that subnet (getifaddrs), for
//                        containers whose address is assigned at start (Docker Swarm mode).
// A name that does not resolve yet (Docker's DNS knows a task only once it runs) is retried
// with exponential backoff until every name resolves or the timeout ends; then a
// PeerResolutionError names each name that did not, with its last error. Loopback and XML
// mode have no names (nothing is resolved there). No Fast DDS here.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "middleware/transport_options.hpp"

namespace swarm::middleware {

/// A name that did not resolve within the timeout, or a subnet with no / several local
/// addresses. The message names every such name and why.
class PeerResolutionError : public TransportError {
 public:
  using TransportError::TransportError;
};

/// One lookup of one name.
struct Lookup {
  enum class Status {
    kResolved,   ///< addresses holds >= 1 IPv4 address (dotted quad)
    kNotYet,     ///< unknown now (NXDOMAIN, no IPv4 record, DNS unreachable): retried
    kFailed,     ///< a lookup that cannot succeed by retrying (resolver misuse, memory)
  };
  Status status = Status::kNotYet;
  std::vector<std::string> addresses;
  std::string error;  ///< kNotYet / kFailed: why (gai_strerror text)
};

/// The system's lookup: getaddrinfo(name, AF_INET, SOCK_DGRAM). EAI_NONAME, EAI_AGAIN,
/// EAI_NODATA, EAI_ADDRFAMILY and EAI_FAIL are kNotYet; other errors kFailed.
Lookup getaddrinfo_ipv4(const std::string& name);

/// The IPv4 addresses of this host's interfaces that are up (getifaddrs), dotted quads.
std::vector<std::string> local_ipv4_addresses();

/// Exponential backoff: the delay after failed attempt k (0-based) is
/// min(first_delay_s * factor^k, max_delay_s); the whole resolution gives up at timeout_s.
struct RetryPolicy {
  double first_delay_s = 0.05;  ///< [s] > 0
  double factor = 2.0;          ///< >= 1
  double max_delay_s = 1.0;     ///< [s] >= first_delay_s
  double timeout_s = 30.0;      ///< [s] >= 0; 0 = one attempt only
  /// [s] the delay after failed attempt `attempt` (0-based).
  double delay_after(int attempt) const;
};

/// What resolve_names uses from the outside world (injectable for tests). Times in seconds.
struct ResolveEnv {
  std::function<Lookup(const std::string&)> lookup = getaddrinfo_ipv4;
  std::function<std::vector<std::string>()> interfaces = local_ipv4_addresses;
  std::function<double()> now_s;             ///< monotonic clock; empty = steady_clock
  std::function<void(double)> sleep_s;       ///< empty = std::this_thread::sleep_for
  /// Called once, before the first wait, with the names still unresolved (for a log line).
  std::function<void(const std::vector<std::string>&)> on_wait;
};

/// True if `options` hold a name resolve_names would resolve (a peer that is not an IPv4
/// literal, or an interface given as a subnet).
bool has_names(const TransportOptions& options);

/// `options` with the interface subnet replaced by the one local address inside it and every
/// peer name by its IPv4 addresses (in order, duplicates dropped; IPv4 peers kept as they
/// are). Unchanged if has_names(options) is false. The interface subnet is checked once
/// more on each retry only while it has no local address. Throws PeerResolutionError (see
/// above) and TransportError for a name that is not syntactically valid.
TransportOptions resolve_names(const TransportOptions& options, const RetryPolicy& policy,
                               const ResolveEnv& env = {});

}  // namespace swarm::middleware
