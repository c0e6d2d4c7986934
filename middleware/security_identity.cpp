#include "middleware/security_identity.hpp"

#include <string>
#include <vector>

#include "middleware/security.hpp"

namespace swarm::middleware {

using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;

void WriterIdentities::set_self(const GuidPrefix_t& prefix, std::optional<int> own_uav) {
  std::lock_guard lock(mutex_);
  self_ = prefix;
  own_uav_ = own_uav;
}

void WriterIdentities::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                              WriterDiscoveryInfo&& info) {
  const GUID_t guid = info.info.guid();
  std::lock_guard lock(mutex_);
  if (info.status == WriterDiscoveryInfo::REMOVED_WRITER) {
    writers_.erase(guid);
    return;
  }
  const std::vector<std::string> names = info.info.m_qos.m_partition.getNames();
  const std::optional<int> uav = uav_of_partitions(names);
  const auto [it, inserted] = writers_.emplace(guid, uav);
  if (!inserted && it->second != uav) it->second = std::nullopt;  // identity changed: revoked
}

bool WriterIdentities::accepts(const GUID_t& writer, int uav_id) const {
  std::lock_guard lock(mutex_);
  if (writer.guidPrefix == self_) return own_uav_ == uav_id;
  const auto it = writers_.find(writer);
  return it != writers_.end() && it->second == uav_id;
}

}  // namespace swarm::middleware
