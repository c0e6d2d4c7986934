#pragma once
// The Topic/DataWriter/DataReader QoS of every topic, built from THE topic table
// (topic_table.hpp; rendered in docs/protocol.md, `swarm topics`). Both ends of a topic take
// their QoS from here with the same QosSizing: a BEST_EFFORT writer and a RELIABLE reader
// silently never match. Types come from idl/swarm_msgs.idl (#include "idl/swarm_msgs.h").

#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

#include "middleware/qos_sizing.hpp"
#include "middleware/topic_table.hpp"

namespace swarm::middleware {

/// The QoS of topic `id` sized by `sizing` (the row's reliability, durability and depth for
/// sizing.mode; KEEP_LAST; resource limits for the swarm; MANUAL_BY_TOPIC liveliness with
/// sizing.liveliness_lease_s where the row has a lease). Writers add the heartbeat period
/// sizing.heartbeat_period() without piggybacked heartbeats and a zero NACK response delay,
/// readers a zero heartbeat response delay (lost samples repaired at once). Throws std::invalid_argument on
/// a sizing with num_uavs < 1, a lease <= 0 or a negative heartbeat period.
eprosima::fastdds::dds::TopicQos topic_qos(TopicId id, const QosSizing& sizing);
eprosima::fastdds::dds::DataWriterQos writer_qos(TopicId id, const QosSizing& sizing);
eprosima::fastdds::dds::DataReaderQos reader_qos(TopicId id, const QosSizing& sizing);

/// Registers every TypeSupport of swarm_msgs.idl with `participant`. Idempotent. Throws
/// std::runtime_error on failure (std::logic_error if a generated name is not the table's).
void register_types(eprosima::fastdds::dds::DomainParticipant& participant);

/// register_types, then find or create the Topic `id` with topic_qos(id, sizing).
/// The participant owns it (deleted by delete_contained_entities()). Throws on failure.
eprosima::fastdds::dds::Topic* get_topic(eprosima::fastdds::dds::DomainParticipant& participant,
                                         TopicId id, const QosSizing& sizing);

/// The partition of agent `recipient_id`'s Pose reader: "swarm/pose/to/<id>". A Pose writer
/// reaches exactly the agents whose partitions its publisher lists.
std::string pose_partition(int recipient_id);

/// UavState of one UAV: topic "swarm/uav_state/<id>" (type and QoS of kUavState).
std::string uav_state_topic_name(int uav_id);
eprosima::fastdds::dds::Topic* get_uav_state_topic(
    eprosima::fastdds::dds::DomainParticipant& participant, int uav_id, const QosSizing& sizing);

}  // namespace swarm::middleware
