// middleware/topics: for every topic and run mode, the QoS a writer offers satisfies the QoS a
// reader of the same topic requests, by the DDS request-vs-offered rules (DDS 1.4 §2.2.3),
// on the real DataWriterQos / DataReaderQos that topics.cpp builds from the topic table; and
// the table's rows are what those QoS say. No participant is created.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include <fastdds/dds/core/policy/QosPolicies.hpp>

#include "middleware/topics.hpp"

namespace swarm::middleware {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

/// Reasons why a reader with `r` would not match a writer with `w` (empty = compatible).
std::vector<std::string> incompatibilities(const fdds::DataWriterQos& w,
                                           const fdds::DataReaderQos& r) {
  std::vector<std::string> why;
  // Reliability: BEST_EFFORT < RELIABLE; offered >= requested.
  if (r.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS &&
      w.reliability().kind != fdds::RELIABLE_RELIABILITY_QOS) {
    why.emplace_back("reliability: reader RELIABLE, writer BEST_EFFORT");
  }
  // Durability: VOLATILE < TRANSIENT_LOCAL < TRANSIENT < PERSISTENT; offered >= requested.
  if (w.durability().kind < r.durability().kind) why.emplace_back("durability");
  // Deadline: offered period <= requested period.
  if (r.deadline().period < w.deadline().period) why.emplace_back("deadline");
  // Liveliness: AUTOMATIC < MANUAL_BY_PARTICIPANT < MANUAL_BY_TOPIC; offered kind >= requested,
  // offered lease <= requested lease.
  if (w.liveliness().kind < r.liveliness().kind) why.emplace_back("liveliness kind");
  if (r.liveliness().lease_duration < w.liveliness().lease_duration) {
    why.emplace_back("liveliness lease");
  }
  // Ownership: the same kind on both ends.
  if (w.ownership().kind != r.ownership().kind) why.emplace_back("ownership");
  // Destination order: BY_RECEPTION < BY_SOURCE; offered >= requested.
  if (w.destination_order().kind < r.destination_order().kind) why.emplace_back("destination order");
  // Data representation: the writer's (first) representation must be one the reader accepts
  // (empty lists: XCDR on both ends).
  const auto& wr = w.representation().m_value;
  const auto& rr = r.type_consistency().representation.m_value;
  const fdds::DataRepresentationId_t offered = wr.empty() ? fdds::XCDR_DATA_REPRESENTATION : wr.front();
  bool accepted = rr.empty() ? offered == fdds::XCDR_DATA_REPRESENTATION : false;
  for (const auto id : rr) accepted = accepted || id == offered;
  if (!accepted) why.emplace_back("data representation");
  return why;
}

/// DDS partition matching for names without wildcards: some name on both sides, or both
/// sides in the default partition (empty lists).
bool partitions_overlap(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  if (a.empty() || b.empty()) return a.empty() && b.empty();
  for (const auto& x : a) {
    for (const auto& y : b) {
      if (x == y) return true;
    }
  }
  return false;
}

std::vector<QosSizing> sizings() {
  std::vector<QosSizing> out;
  for (RunMode mode : {RunMode::kLockstep, RunMode::kRealtime}) {
    for (int n : {1, 10, 60, 100}) {
      QosSizing s;
      s.num_uavs = n;
      s.mode = mode;
      s.liveliness_lease_s = liveliness_lease_for(n);
      out.push_back(s);
    }
  }
  return out;
}

TEST(TopicQosMatch, EveryWriterSatisfiesEveryReaderOfItsTopic) {
  for (const QosSizing& s : sizings()) {
    for (const TopicSpec& t : kTopics) {
      const auto w = writer_qos(t.id, s);
      const auto r = reader_qos(t.id, s);
      const auto why = incompatibilities(w, r);
      std::string all;
      for (const auto& reason : why) all += reason + "; ";
      EXPECT_TRUE(why.empty()) << t.name << " " << to_string(s.mode) << " N=" << s.num_uavs
                               << ": " << all;
    }
  }
}

TEST(TopicQosMatch, TheCheckCatchesMismatches) {
  QosSizing s;
  s.mode = RunMode::kRealtime;
  auto w = writer_qos(TopicId::kPose, s);  // best-effort in realtime
  const auto r_lockstep = reader_qos(TopicId::kPose, QosSizing{});
  EXPECT_FALSE(incompatibilities(w, r_lockstep).empty());  // reliable reader, volatile writer
  w = writer_qos(TopicId::kControl, QosSizing{});
  auto r = reader_qos(TopicId::kControl, QosSizing{});
  r.liveliness().lease_duration = Duration_t(0.1);  // asks for a shorter lease than offered
  EXPECT_FALSE(incompatibilities(w, r).empty());
  r = reader_qos(TopicId::kControl, QosSizing{});
  r.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
  EXPECT_FALSE(incompatibilities(w, r).empty());
  r = reader_qos(TopicId::kControl, QosSizing{});
  r.deadline().period = Duration_t(0.5);  // the writer offers none (infinite)
  EXPECT_FALSE(incompatibilities(w, r).empty());
}

TEST(TopicQosMatch, QosIsTheTableRow) {
  for (const QosSizing& s : sizings()) {
    for (const TopicSpec& t : kTopics) {
      const ModeQos& row = t.qos(s.mode);
      const auto w = writer_qos(t.id, s);
      const auto r = reader_qos(t.id, s);
      const auto tq = topic_qos(t.id, s);
      const auto reliability = row.reliability == Reliability::kReliable
                                   ? fdds::RELIABLE_RELIABILITY_QOS
                                   : fdds::BEST_EFFORT_RELIABILITY_QOS;
      const auto durability = row.durability == Durability::kTransientLocal
                                  ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                                  : fdds::VOLATILE_DURABILITY_QOS;
      const int instances = t.keyed ? s.num_uavs + s.spare_readers : 1;
      EXPECT_EQ(w.reliability().kind, reliability) << t.name;
      EXPECT_EQ(r.reliability().kind, reliability) << t.name;
      EXPECT_EQ(tq.reliability().kind, reliability) << t.name;
      EXPECT_EQ(w.durability().kind, durability) << t.name;
      EXPECT_EQ(r.durability().kind, durability) << t.name;
      EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS) << t.name;
      EXPECT_EQ(w.history().depth, row.depth) << t.name;
      EXPECT_EQ(r.history().depth, row.depth) << t.name;
      EXPECT_EQ(r.resource_limits().max_instances, instances) << t.name;
      EXPECT_EQ(w.resource_limits().max_samples_per_instance, row.depth) << t.name;
      if (t.liveliness) {
        EXPECT_EQ(w.liveliness().kind, fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS) << t.name;
        EXPECT_EQ(r.liveliness().kind, fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS) << t.name;
        EXPECT_EQ(w.liveliness().lease_duration, Duration_t(s.liveliness_lease_s)) << t.name;
        EXPECT_LT(w.liveliness().announcement_period, w.liveliness().lease_duration) << t.name;
      } else {
        EXPECT_EQ(w.liveliness().lease_duration, eprosima::fastrtps::c_TimeInfinite) << t.name;
        EXPECT_EQ(r.liveliness().lease_duration, eprosima::fastrtps::c_TimeInfinite) << t.name;
      }
      EXPECT_TRUE(w.reliable_writer_qos().disable_heartbeat_piggyback) << t.name;
      EXPECT_EQ(w.reliable_writer_qos().times.heartbeatPeriod, Duration_t(s.heartbeat_period()))
          << t.name;
    }
  }
}

TEST(TopicQosMatch, PosePartitionsReachExactlyTheRecipients) {
  // Agent j's Pose reader sits in {pose_partition(j)}; a writer's publisher in the partitions
  // of its recipients. Fast DDS matches partition names with fnmatch: none may be a pattern.
  std::set<std::string> seen;
  for (int j = 0; j < 200; ++j) {
    const std::string p = pose_partition(j);
    EXPECT_EQ(p.find_first_of("*?[]\\"), std::string::npos) << p;
    EXPECT_TRUE(seen.insert(p).second) << p;
  }
  const std::vector<std::string> writer = {pose_partition(2), pose_partition(5)};
  for (int j = 0; j < 10; ++j) {
    EXPECT_EQ(partitions_overlap(writer, {pose_partition(j)}), j == 2 || j == 5) << j;
  }
  // Every other topic: writer and reader in the default partition.
  EXPECT_TRUE(partitions_overlap({}, {}));
  EXPECT_FALSE(partitions_overlap({}, {pose_partition(1)}));
  EXPECT_EQ(uav_state_topic_name(7), "swarm/uav_state/7");
}

}  // namespace
}  // namespace swarm::middleware
