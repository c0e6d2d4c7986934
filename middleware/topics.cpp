#include "middleware/topics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fastdds/dds/topic/TypeSupport.hpp>

#include "idl/swarm_msgsPubSubTypes.h"
#include "middleware/guarded_type.hpp"

namespace swarm::middleware {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {

/// The QoS that both ends of a topic share, from its row of kTopics; applied to TopicQos,
/// DataWriterQos and DataReaderQos alike, so writer and reader cannot disagree.
struct Common {
  fdds::ReliabilityQosPolicyKind reliability = fdds::RELIABLE_RELIABILITY_QOS;
  fdds::DurabilityQosPolicyKind durability = fdds::VOLATILE_DURABILITY_QOS;
  int depth = 1;       // KEEP_LAST depth per instance
  int instances = 1;
  bool liveliness = false;  // MANUAL_BY_TOPIC lease lease_s; else infinite (no death detection)
  double lease_s = kLivelinessLeaseS;  // [s]
};

Common common(TopicId id, const QosSizing& s) {
  if (s.num_uavs < 1) throw std::invalid_argument("QosSizing::num_uavs must be >= 1");
  if (!(s.liveliness_lease_s > 0.0) || !std::isfinite(s.liveliness_lease_s) ||
      !(s.heartbeat_period_s >= 0.0) || !std::isfinite(s.heartbeat_period_s)) {
    throw std::invalid_argument(
        "QosSizing: lease must be finite and > 0, heartbeat period finite and >= 0");
  }
  const TopicSpec& t = topic_spec(id);
  const ModeQos& q = t.qos(s.mode);
  Common c;
  c.reliability = q.reliability == Reliability::kReliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                          : fdds::BEST_EFFORT_RELIABILITY_QOS;
  c.durability = q.durability == Durability::kTransientLocal
                     ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                     : fdds::VOLATILE_DURABILITY_QOS;
  c.depth = q.depth;
  // Keyed topics: room for a few instances beyond the swarm, so that a sample with an unknown
  // uav id reaches the application (to be counted as rejected) instead of the reader's limits.
  c.instances = t.keyed ? s.num_uavs + std::max(0, s.spare_readers) : 1;
  c.liveliness = t.liveliness;
  c.lease_s = s.liveliness_lease_s;
  return c;
}

template <class Qos>
void apply_common(Qos& q, const Common& c) {
  q.reliability().kind = c.reliability;
  // A reliable writer whose history is full (KEEP_LAST never is) would block write() this
  // long; keep it short so a stuck reader cannot stall the sim for long.
  q.reliability().max_blocking_time = Duration_t(0.1);
  q.durability().kind = c.durability;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = c.depth;
  // Sized to the swarm (default max_instances = 10 drops UAV 11.. silently).
  q.resource_limits().max_instances = c.instances;
  q.resource_limits().max_samples_per_instance = c.depth;
  q.resource_limits().max_samples = c.instances * c.depth;
  q.resource_limits().allocated_samples = std::min(c.instances * c.depth, 256);
  if (c.liveliness) {
    // Writer AND reader MANUAL_BY_TOPIC: in Fast DDS 2.9.1 a reader of kind AUTOMATIC (or
    // MANUAL_BY_PARTICIPANT) renews EVERY writer it tracks whenever any participant's
    // liveliness message or any data arrives, so a SIGKILLed writer is never declared dead
    // while another process is alive (fixed upstream in 2.6.8 / 2.10.4 / 2.13.4 / 2.14.1,
    // eProsima/Fast-DDS#4501; never in 2.9). MANUAL_BY_TOPIC entries are renewed per writer.
    q.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = Duration_t(c.lease_s);
    q.liveliness().announcement_period = Duration_t(c.lease_s * kLivelinessPeriodFraction);
  }
}


template <class PubSubType>
void register_one(fdds::DomainParticipant& p, const char* expected_name) {
  if (p.find_type(expected_name).get() != nullptr) return;
  fdds::TypeSupport ts(new GuardedPubSubType<PubSubType>());
  if (ts.get_type_name() != expected_name) {
    throw std::logic_error(std::string("generated type name '") + ts.get_type_name() +
                           "' != '" + expected_name + "' (topic_table.hpp out of date with the IDL)");
  }
  // No TypeObjects in discovery: nothing needs them without content filters, and building
  // remote ones crashed about 1 agent start in 130 in Fast DDS 2.9.1.
  ts->auto_fill_type_object(false);
  ts->auto_fill_type_information(false);
  if (ts.register_type(&p) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(std::string("could not register DDS type ") + expected_name);
  }
}

}  // namespace

fdds::TopicQos topic_qos(TopicId id, const QosSizing& sizing) {
  fdds::TopicQos q = fdds::TOPIC_QOS_DEFAULT;
  apply_common(q, common(id, sizing));
  return q;
}

fdds::DataWriterQos writer_qos(TopicId id, const QosSizing& sizing) {
  const Common c = common(id, sizing);
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  apply_common(q, c);
  // Repair timing (qos_sizing.hpp, heartbeat_period_for): a periodic heartbeat every H and
  // no piggybacked one (a lockstep writer's next sample waits for the tick, so a piggybacked
  // heartbeat never announces a loss in time; it only makes every reader answer every sample),
  // a NACK answered at once and never suppressed.
  q.reliable_writer_qos().times.heartbeatPeriod = Duration_t(sizing.heartbeat_period());
  q.reliable_writer_qos().disable_heartbeat_piggyback = true;
  q.reliable_writer_qos().times.nackResponseDelay = Duration_t(0.0);
  q.reliable_writer_qos().times.nackSupressionDuration = Duration_t(0.0);
  // SYNCHRONOUS publishing (the default): write() sends from the calling thread, the
  // lowest latency for the lockstep round trip.
  q.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  // Keyed types never use data-sharing in 2.9.1; say so instead of relying on AUTO.
  q.data_sharing().off();
  return q;
}

fdds::DataReaderQos reader_qos(TopicId id, const QosSizing& sizing) {
  const Common c = common(id, sizing);
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  apply_common(q, c);
  // A heartbeat that shows a gap is answered with a NACK at once (default: after 5 ms).
  q.reliable_reader_qos().times.heartbeatResponseDelay = Duration_t(0.0);
  q.data_sharing().off();
  return q;
}

void register_types(fdds::DomainParticipant& participant) {
  register_one<swarm::msgs::ScenarioInfoPubSubType>(participant, type_name(TopicId::kScenarioInfo));
  register_one<swarm::msgs::RunStatusPubSubType>(participant, type_name(TopicId::kRunStatus));
  register_one<swarm::msgs::TickInfoPubSubType>(participant, type_name(TopicId::kTickInfo));
  register_one<swarm::msgs::UavStatePubSubType>(participant, type_name(TopicId::kUavState));
  register_one<swarm::msgs::TargetDistancesPubSubType>(participant,
                                                       type_name(TopicId::kTargetDistances));
  register_one<swarm::msgs::PosePubSubType>(participant, type_name(TopicId::kPose));
  register_one<swarm::msgs::ControlPubSubType>(participant, type_name(TopicId::kControl));
  register_one<swarm::msgs::AgentStatusPubSubType>(participant, type_name(TopicId::kAgentStatus));
  register_one<swarm::msgs::TelemetryPubSubType>(participant, type_name(TopicId::kTelemetry));
}

namespace {
fdds::Topic* find_or_create(fdds::DomainParticipant& participant, const std::string& name,
                            TopicId id, const QosSizing& sizing) {
  register_types(participant);
  if (auto* desc = participant.lookup_topicdescription(name)) {
    if (auto* topic = dynamic_cast<fdds::Topic*>(desc)) return topic;
    throw std::runtime_error("'" + name + "' exists but is not a Topic");
  }
  auto* topic = participant.create_topic(name, type_name(id), topic_qos(id, sizing));
  if (topic == nullptr) throw std::runtime_error("could not create topic " + name);
  return topic;
}
}  // namespace

fdds::Topic* get_topic(fdds::DomainParticipant& participant, TopicId id,
                       const QosSizing& sizing) {
  return find_or_create(participant, topic_name(id), id, sizing);
}

std::string uav_state_topic_name(int uav_id) {
  return std::string(topic_name(TopicId::kUavState)) + "/" + std::to_string(uav_id);
}

std::string pose_partition(int recipient_id) {
  return kPosePartitionPrefix + std::to_string(recipient_id);
}

fdds::Topic* get_uav_state_topic(fdds::DomainParticipant& participant, int uav_id,
                                 const QosSizing& sizing) {
  return find_or_create(participant, uav_state_topic_name(uav_id), TopicId::kUavState, sizing);
}

}  // namespace swarm::middleware
