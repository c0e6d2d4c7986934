#pragma once
// GuardedPubSubType<T>: a fastddsgen PubSubType whose deserialize() never throws.
// The generated code catches only NotEnoughMemoryException; fastcdr throws BadParamException
// for a bad encapsulation kind or a boolean byte other than 0 / 1, which would reach the
// listener thread and terminate the process. Here any fastcdr exception makes deserialize()
// return false, and Fast DDS drops that sample (docs/fuzzing.md, finding 2).

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace swarm::middleware {

template <class PubSubType>
class GuardedPubSubType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace swarm::middleware
