#pragma once
// GuardedPubSubType<T>: a fastddsgen PubSubType made safe for what Fast DDS 2.9.1 does with it.
//
// 1. deserialize() never throws. The generated code catches only NotEnoughMemoryException;
//    fastcdr throws BadParamException for a bad encapsulation kind or a boolean byte other than
//    0 / 1, which would reach the listener thread and terminate the process. Here any fastcdr
//    exception makes deserialize() return false, and Fast DDS drops that sample
//    (docs/fuzzing.md, finding 2).
// 2. getKey() is serialised. The generated getKey() serialises the key into the type's one
//    m_keyBuffer (and hashes it in its one m_md5); one registered type object serves every
//    writer and reader of its topic in a participant, and 2.9.1 calls getKey() from write()
//    (the application's thread) and from each receive thread (a DATA carries no key hash
//    unless the reader asks for inline QoS). Unserialised, a concurrent read of another UAV's
//    row could give a written sample that UAV's instance handle: the sample then sat in the
//    writer's history for good (docs/protocol.md "Acknowledgements and repair"). Upstream's
//    generated code takes a mutex here since 3.x (compute_key_mtx_).

#include <mutex>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/InstanceHandle.h>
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

  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override {
    const std::lock_guard<std::mutex> lock(key_mutex_);
    return PubSubType::getKey(data, handle, force_md5);
  }

 private:
  std::mutex key_mutex_;
};

}  // namespace swarm::middleware
