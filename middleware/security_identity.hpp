#pragma once
// The per-UAV identity check of secure mode (docs/security.md): the permissions of "uav-<j>"
// let it publish agent topics only in DDS partition "swarm/uav/<j>" (the access-control plugin
// refuses any other writer, locally and on every remote participant), and a reader accepts an
// agent-topic sample only if its writer was announced in the partition of the sample's uav_id.
// WriterIdentities learns each writer's partition from discovery (before it can match).

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/common/Guid.h>
#include <map>
#include <mutex>
#include <optional>

namespace swarm::middleware {

class WriterIdentities : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  /// This participant's own writers (same GUID prefix) speak for `own_uav` (nullopt: the sim,
  /// which writes no agent topic). Call before any sample is taken.
  void set_self(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix, std::optional<int> own_uav);

  /// Records the writer's UAV id (middleware/security.hpp uav_of_partitions) when it is first
  /// discovered; a later announcement with another id revokes it (its samples are refused).
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

  /// True iff `writer` may speak for UAV `uav_id`: it is this participant's own (and this is
  /// that UAV's agent), or it was discovered in exactly the partition of `uav_id` and never
  /// re-announced with another. Thread-safe.
  bool accepts(const eprosima::fastrtps::rtps::GUID_t& writer, int uav_id) const;

 private:
  mutable std::mutex mutex_;
  eprosima::fastrtps::rtps::GuidPrefix_t self_;
  std::optional<int> own_uav_;
  // Writer -> its UAV id; nullopt = none, malformed or revoked.
  std::map<eprosima::fastrtps::rtps::GUID_t, std::optional<int>> writers_;
};

}  // namespace swarm::middleware
