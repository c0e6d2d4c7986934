#pragma once
// DomainParticipant creation for every dds-swarm process, with the network it may use made
// explicit (TransportOptions). LOOPBACK ONLY by default: such a participant never sends a
// packet off 127.0.0.1; an interface or XML profile must be asked for, and a QoS that would
// use every interface is refused. How and why: docs/network.md.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "middleware/transport_options.hpp"

namespace swarm::middleware {

/// delete_contained_entities() then delete_participant() (the only safe order in 2.9).
struct ParticipantDeleter {
  void operator()(eprosima::fastdds::dds::DomainParticipant* participant) const noexcept;
};
using ParticipantPtr = std::unique_ptr<eprosima::fastdds::dds::DomainParticipant,
                                       ParticipantDeleter>;

/// Participant lease and announcement period of the participants built here (not XML mode).
/// Only governs when a dead participant's endpoints are freed; fast death detection is the
/// writers' liveliness (qos_sizing.hpp).
inline constexpr double kParticipantLeaseS = 30.0;         ///< [s]
inline constexpr double kParticipantAnnouncementS = 3.0;   ///< [s]

/// Interface mode: UDP sends never block (a full socket buffer is a lost datagram, repaired
/// by the reliable protocol) — a dead peer's unresolved address (ARP) holds queued datagrams
/// against the one send socket, and a blocking send then stalls every writer of the process
/// for seconds — and these send/receive buffers when --dds-socket-buffer is not given (the
/// kernel caps them at net.core.wmem_max / rmem_max). Loopback has no address to resolve and
/// keeps blocking sends and the OS default buffers.
inline constexpr std::uint32_t kInterfaceSocketBufferBytes = 1u << 20;  ///< [bytes]

/// Builds (and validates) the participant QoS for `options`; no participant is created.
/// kXmlProfile loads the file into the DomainParticipantFactory (a side effect). Loopback
/// mode also refuses a non-loopback ROS_DISCOVERY_SERVER. Throws TransportError on invalid
/// options, names not yet resolved (resolve_names), or an unsafe result.
eprosima::fastdds::dds::DomainParticipantQos make_participant_qos(
    std::string_view name, const TransportOptions& options);

/// Names in `options` (--dds-peer NAME, --dds-interface CIDR) resolved first, retried for
/// options.name_timeout_s (peer_resolution.hpp; blocks that long at most, logging once what
/// it waits for), then make_participant_qos + DomainParticipantFactory::create_participant.
/// Never returns null:
/// throws TransportError (with the reason) instead.
ParticipantPtr create_participant(std::string_view name, const TransportOptions& options);

/// Reasons why `qos` would use EVERY network interface (empty = none): builtin transports
/// on, a socket transport (also under a chaining transport) with an empty or wildcard
/// interface whitelist, or a transport type this check does not know.
std::vector<std::string> every_interface_problems(
    const eprosima::fastdds::dds::DomainParticipantQos& qos);

/// Stricter: reasons why `qos` could send anything off loopback (empty = loopback only):
/// every_interface_problems plus any whitelist entry, locator or initial peer that is not
/// 127.x.x.x, any multicast locator, or no metatraffic unicast locator (multicast announces).
std::vector<std::string> loopback_problems(
    const eprosima::fastdds::dds::DomainParticipantQos& qos);

/// Throws TransportError listing every_interface_problems(qos), if any.
void require_not_every_interface(const eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace swarm::middleware
