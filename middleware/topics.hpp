#pragma once
// Every topic of dds-swarm: its name, type, and Topic/DataWriter/DataReader QoS, in one place
// (Aerostack2 style). Both ends of a topic take their QoS from here with the SAME QosSizing:
// a BEST_EFFORT writer and a RELIABLE reader silently never match.
//
//   topic                    type             from -> to        QoS (lockstep)                 why
//   swarm/scenario_info      ScenarioInfo     sim -> all        RELIABLE, TRANSIENT_LOCAL, 1   late joiners get the run
//   swarm/run_status         RunStatus        sim -> all        RELIABLE, TRANSIENT_LOCAL, 1   phase + live UAVs, written on change: joiners see a taken id
//   swarm/tick_info          TickInfo         sim -> all        RELIABLE, KEEP_LAST 4, lease   every round counts; its lease tells agents the sim died
//                                                               (lease: liveliness_lease_for(N), published in ScenarioInfo)
//   swarm/uav_state/<id>     UavState         sim -> agent id   RELIABLE, KEEP_LAST 2          one topic per UAV: each agent gets only its own state
//   swarm/target_distances   TargetDistances  agent -> all      RELIABLE, KEEP_LAST 2/UAV      the table: every row of tick k is needed (N^2)
//   swarm/pose               Pose             agent -> peers    RELIABLE, KEEP_LAST 2/UAV,     only to the agents that need it: one DDS partition
//                                                               partitions                     per recipient (pose_partition), N k not N^2
//   swarm/control            Control          agent -> sim      RELIABLE, KEEP_LAST 2/UAV,     never lose one; its lease tells the sim an
//                                                               lease                          agent died
//   swarm/agent_status       AgentStatus      agent -> sim      RELIABLE, TRANSIENT_LOCAL,     joins, and duplicate ids, even for a late sim
//                                                               lease
// Lockstep: the per-tick topics (TickInfo, UavState, TargetDistances, Pose, Control) are also
// TRANSIENT_LOCAL, so a sample written before its reader matched is not lost.
// Realtime mode: UavState, TargetDistances and Pose are BEST_EFFORT KEEP_LAST 1, VOLATILE (the
// latest sample is all that matters and a lost one is replaced one tick later).
//
// Why no content filters: writer-side ContentFilteredTopic filtering ("uav_id = %0",
// "recipient_id = %0") crashed the writing process (SIGSEGV in the filter evaluation called
// from write()) when filtered readers came and went — an agent killed and restarted — in
// 4 of 4 churn runs with Fast DDS 2.9.1; per-UAV topics survived 4 of 4 and cost ~10x fewer
// datagrams per state. So UavState has one topic per UAV, and Pose is steered by partitions:
// agent j's Pose reader sits in a subscriber of the one partition pose_partition(j); agent
// i's Pose writer sits in a publisher whose partitions are those of its current recipients
// (its pose peers, those that may become peers within PoseRecipients::kLeadTicks, and recent
// peers: agent/pose_recipients.hpp, AgentCore::upcoming_pose_peers), changed with
// Publisher::set_qos — a matching change, not a filter evaluated on write. A recipient that
// matches after the pose of its tick was written still gets it (the lockstep Pose writer is
// TRANSIENT_LOCAL), but only after a heartbeat: hence addressing ahead of need.
//
// Types come from idl/swarm_msgs.idl (generated at build time, #include "idl/swarm_msgs.h").

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

#include "middleware/qos_sizing.hpp"

namespace swarm::middleware {

enum class TopicId {
  kScenarioInfo,
  kRunStatus,
  kTickInfo,
  kUavState,
  kTargetDistances,
  kPose,
  kControl,
  kAgentStatus
};

inline constexpr TopicId kAllTopics[] = {TopicId::kScenarioInfo, TopicId::kRunStatus,
                                         TopicId::kTickInfo,     TopicId::kUavState,
                                         TopicId::kTargetDistances, TopicId::kPose,
                                         TopicId::kControl,      TopicId::kAgentStatus};

/// DDS topic names.
inline constexpr const char* kScenarioInfoTopic = "swarm/scenario_info";
inline constexpr const char* kRunStatusTopic = "swarm/run_status";
inline constexpr const char* kTickInfoTopic = "swarm/tick_info";
inline constexpr const char* kUavStateTopic = "swarm/uav_state";  ///< prefix: swarm/uav_state/<id>
inline constexpr const char* kTargetDistancesTopic = "swarm/target_distances";
inline constexpr const char* kPoseTopic = "swarm/pose";
inline constexpr const char* kControlTopic = "swarm/control";
inline constexpr const char* kAgentStatusTopic = "swarm/agent_status";

const char* topic_name(TopicId id);
/// Registered type name, as generated by fastddsgen ("swarm::msgs::UavState", ...).
const char* type_name(TopicId id);

eprosima::fastdds::dds::TopicQos topic_qos(TopicId id, const QosSizing& sizing);
eprosima::fastdds::dds::DataWriterQos writer_qos(TopicId id, const QosSizing& sizing);
eprosima::fastdds::dds::DataReaderQos reader_qos(TopicId id, const QosSizing& sizing);

/// Registers every TypeSupport of swarm_msgs.idl with `participant`. Idempotent. Throws
/// std::runtime_error on failure.
void register_types(eprosima::fastdds::dds::DomainParticipant& participant);

/// register_types, then find or create the Topic `id` with topic_qos(id, sizing).
/// The participant owns it (deleted by delete_contained_entities()). Throws on failure.
eprosima::fastdds::dds::Topic* get_topic(eprosima::fastdds::dds::DomainParticipant& participant,
                                         TopicId id, const QosSizing& sizing);

/// The partition of UAV `recipient_id`'s Pose reader: "swarm/pose/to/<id>". A Pose writer
/// reaches exactly the agents whose partitions its publisher lists.
std::string pose_partition(int recipient_id);

/// UavState of one UAV: topic "swarm/uav_state/<id>" (type and QoS of kUavState).
std::string uav_state_topic_name(int uav_id);
eprosima::fastdds::dds::Topic* get_uav_state_topic(
    eprosima::fastdds::dds::DomainParticipant& participant, int uav_id, const QosSizing& sizing);

}  // namespace swarm::middleware
