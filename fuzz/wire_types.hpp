#pragma once
// The wire types of idl/swarm_msgs.idl as the fuzz_wire target and its corpus generator see
// them: a type index (the first input byte), the generated TopicDataType's serialize /
// deserialize on a SerializedPayload_t, and nothing else.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"

namespace swarm::fuzz {

/// Input byte 0 (mod kNumWireTypes) picks the type, in this order.
enum class WireType : std::uint8_t {
  kScenarioInfo, kRunStatus, kTickInfo, kUavState, kTargetDistances, kPose, kControl,
  kAgentStatus,
};
inline constexpr std::size_t kNumWireTypes = 8;
std::string_view name(WireType t);

/// Input byte 1 (mod kNumHeaderModes): how the rest of the input becomes the payload.
enum class HeaderMode : std::uint8_t {
  kRaw,           ///< as is: the input carries its own 4-byte encapsulation (or garbage)
  kLittleEndian,  ///< a valid CDR_LE encapsulation {0, 1, 0, 0} is put in front
  kBigEndian,     ///< a valid CDR_BE encapsulation {0, 0, 0, 0} is put in front
};
inline constexpr std::size_t kNumHeaderModes = 3;

/// The serialized sample (encapsulation included) as the type's serialize() writes it.
/// Aborts if serialize() fails (it cannot for a sample built in memory).
template <class PubSub, class T>
std::vector<std::uint8_t> serialize(T& sample) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) std::abort();
  return {payload.data, payload.data + payload.length};
}

/// deserialize() of `bytes` (a payload of exactly that length) into `out`, as a DataReader
/// does when the sample is taken. Whatever deserialize() throws propagates.
template <class PubSub, class T>
bool deserialize(const std::vector<std::uint8_t>& bytes, T& out) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  return type.deserialize(&payload, &out);
}

}  // namespace swarm::fuzz
