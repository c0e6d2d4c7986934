// GuardedPubSubType: a malformed sample is refused (deserialize() == false), never thrown
// into the listener thread; a sound one still round-trips; getKey() from several threads at
// once gives every sample its own instance.
#include "middleware/guarded_type.hpp"

#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "idl/swarm_msgs.h"
#include "idl/swarm_msgsPubSubTypes.h"

namespace swarm::middleware {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

SerializedPayload_t serialized_tick(std::int64_t tick, bool finished) {
  msgs::TickInfoPubSubType type;
  msgs::TickInfo t;
  t.tick(tick);
  t.finished(finished);
  SerializedPayload_t payload(type.getSerializedSizeProvider(&t)());
  EXPECT_TRUE(type.serialize(&t, &payload));
  return payload;
}

TEST(GuardedPubSubType, ASoundSampleRoundTrips) {
  SerializedPayload_t payload = serialized_tick(42, true);
  GuardedPubSubType<msgs::TickInfoPubSubType> guarded;
  msgs::TickInfo out;
  ASSERT_TRUE(guarded.deserialize(&payload, &out));
  EXPECT_EQ(out.tick(), 42);
  EXPECT_TRUE(out.finished());
}

TEST(GuardedPubSubType, ABadEncapsulationIsRefusedNotThrown) {
  SerializedPayload_t payload = serialized_tick(7, false);
  payload.data[1] = 5;  // encapsulation kind 5: fastcdr throws BadParamException
  msgs::TickInfoPubSubType plain;
  msgs::TickInfo out;
  EXPECT_ANY_THROW(plain.deserialize(&payload, &out));  // what the generated type does
  GuardedPubSubType<msgs::TickInfoPubSubType> guarded;
  EXPECT_NO_THROW(EXPECT_FALSE(guarded.deserialize(&payload, &out)));
}

TEST(GuardedPubSubType, ABooleanByteOtherThanZeroOrOneIsRefused) {
  // finished is TickInfo's only boolean: the one byte that differs between the two encodings.
  SerializedPayload_t a = serialized_tick(7, false);
  SerializedPayload_t b = serialized_tick(7, true);
  ASSERT_EQ(a.length, b.length);
  std::uint32_t at = a.length;
  for (std::uint32_t i = 0; i < a.length; ++i) {
    if (a.data[i] != b.data[i]) at = i;
  }
  ASSERT_LT(at, a.length);
  b.data[at] = 2;
  msgs::TickInfoPubSubType plain;
  msgs::TickInfo out;
  EXPECT_ANY_THROW(plain.deserialize(&b, &out));
  GuardedPubSubType<msgs::TickInfoPubSubType> guarded;
  EXPECT_NO_THROW(EXPECT_FALSE(guarded.deserialize(&b, &out)));
}

// What write() on one thread and a receive thread do at once in an agent: key TargetDistances
// rows of different UAVs with the participant's one type object. Every handle must be its own
// UAV's (with the generated type alone, 2 threads x 200,000 keys gave wrong handles here).
TEST(GuardedPubSubType, KeysComputedOnSeveralThreadsAtOnceAreEachTheirOwn) {
  using eprosima::fastrtps::rtps::InstanceHandle_t;
  GuardedPubSubType<msgs::TargetDistancesPubSubType> type;
  constexpr int kThreads = 4;
  constexpr int kKeys = 200000;
  std::vector<InstanceHandle_t> expected(kThreads);
  for (int i = 0; i < kThreads; ++i) {
    msgs::TargetDistances row;
    row.uav_id(100 + i);
    ASSERT_TRUE(type.getKey(&row, &expected[static_cast<std::size_t>(i)]));
  }
  ASSERT_NE(expected[0], expected[1]);
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      msgs::TargetDistances row;
      row.uav_id(100 + i);
      for (int k = 0; k < kKeys; ++k) {
        InstanceHandle_t h;
        if (!type.getKey(&row, &h) || h != expected[static_cast<std::size_t>(i)]) ++wrong;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(wrong.load(), 0) << "of " << kThreads * kKeys << " keys";
}

}  // namespace
}  // namespace swarm::middleware
