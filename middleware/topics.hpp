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

enum class RunMode {
  kLockstep,  ///< every sample of every tick is needed: RELIABLE everywhere
  kRealtime,  ///< only the latest matters: Pose / TargetDistances / UavState BEST_EFFORT
};
/// "lockstep" | "realtime" (the ScenarioInfo::mode strings); throws std::invalid_argument.
RunMode parse_run_mode(std::string_view s);
std::string_view to_string(RunMode m);

/// Death detection. TickInfo (sim), Control and AgentStatus (agents) writers offer a
/// MANUAL_BY_TOPIC liveliness lease of kLivelinessLeaseS; every write() asserts it and a
/// LivelinessKeeper asserts writers that stayed silent for a period. Readers get
/// on_liveliness_changed (not_alive_count + 1) once a lease passes without an assertion.
/// Why MANUAL_BY_TOPIC on both ends: in Fast DDS 2.9.1 a reader of kind AUTOMATIC (or
/// MANUAL_BY_PARTICIPANT) renews EVERY writer it tracks whenever any participant's liveliness
/// message or any data arrives, so a SIGKILLed writer is never declared dead while another
/// process lives (eProsima/Fast-DDS#4501, fixed in 2.10.4 and later, never in 2.9).
/// Detection delay is in [lease - period, lease]. The lease of a run is
/// liveliness_lease_for(num_uavs), chosen by the sim and published in ScenarioInfo.
inline constexpr double kLivelinessLeaseS = 0.5;          ///< [s] lease of swarms <= 15 UAVs
inline constexpr double kLivelinessAnnouncementS = 0.15;  ///< [s] keeper period at that lease
/// Keeper period / lease (0.15 / 0.5): a writer silent for this fraction of its lease is
/// asserted explicitly, leaving 70 % of the lease for the assertion to arrive.
inline constexpr double kLivelinessPeriodFraction = kLivelinessAnnouncementS / kLivelinessLeaseS;

/// [s] The liveliness lease of a swarm of `num_uavs` agents: kLivelinessLeaseS up to 15 UAVs,
/// then num_uavs / 30 s (1 s at 30, 2 s at 60, 3.3 s at 100). Why it grows: all agents of a
/// swarm usually share one host, whose CPU is saturated by the per-tick traffic (N^2 rows)
/// and by discovery; measured on 2 cores at N = 60, 0.5 s leases expired for 12 of 60 living
/// agents (assertions queued behind a loaded receive thread) and 13 agents gave the sim up.
/// A lost agent is detected after about this lease (+ the sim's confirmation, 0.6 lease).
double liveliness_lease_for(int num_uavs);

/// Reliable writers: no heartbeat piggybacked on DATA, a periodic heartbeat instead.
/// Why: in lockstep every writer writes one sample per topic and tick, and the next one only
/// after the tick completes, so a piggybacked heartbeat never helps repair a loss (the sample
/// that would carry it waits for the lost one); all it does is make every reader answer every
/// sample with an ACKNACK. Without it (Fast DDS `disable_heartbeat_piggyback`) readers
/// acknowledge once per heartbeat period for all samples since: measured on 2 cores, replayed
/// lockstep pattern of lattice_10, 104 -> 144 ticks/s; `swarm run` 86-90 -> 110 ticks/s,
/// identical trajectories. KEEP_LAST histories never wait for acknowledgements.
/// The period bounds how long a lost sample stalls a lockstep tick (it is repaired when the
/// next heartbeat makes the reader NACK it) and sets the acknowledgement traffic (one
/// heartbeat + ACKNACK per matched reader and period while samples are unacknowledged).
inline constexpr double kHeartbeatPeriodS = 0.1;  ///< [s] period of swarms <= 10 UAVs

/// [s] The reliable-writer heartbeat period of a swarm of `num_uavs`: kHeartbeatPeriodS up to
/// 10 UAVs, then num_uavs / 100 s (0.3 s at 30, 0.6 s at 60, 1 s at 100). Why it grows: the
/// heartbeat traffic is ~N^2 / period per second (every row writer heartbeats every agent),
/// which at N = 30 was as much as the ticks' own; a larger swarm's ticks are longer anyway
/// (replayed lattice_30 pattern: 11.4 ticks/s at 0.1 s, 13.8 at 0.2 s, 16.3 at 0.3 s).
/// Writer-local: processes need not agree on it; each derives it from the scenario's N.
double heartbeat_period_for(int num_uavs);

/// Sizes the QoS to the swarm. Fast DDS defaults are max_instances = 10 (a reader then
/// silently drops UAVs 11..N) and 32 writer-side filtered readers (reader 33.. gets every
/// sample and filters locally): both are replaced by values derived from num_uavs.
struct QosSizing {
  int num_uavs = 1;                ///< UAVs of the scenario (= keyed instances), >= 1
  RunMode mode = RunMode::kLockstep;
  int spare_readers = 8;           ///< extra filtered readers (monitors, tests) per writer
  /// [s] reliable writers' heartbeat period; 0 (the default): heartbeat_period_for(num_uavs)
  double heartbeat_period_s = 0.0;
  double liveliness_lease_s = kLivelinessLeaseS;  ///< [s] lease of the topics that have one

  /// [s] The period writers use: heartbeat_period_s, or the swarm's if that is 0.
  double heartbeat_period() const {
    return heartbeat_period_s == 0.0 ? heartbeat_period_for(num_uavs) : heartbeat_period_s;
  }
};

/// History depth per instance (KEEP_LAST). Lockstep never has more than one tick in flight
/// per UAV; 2 leaves margin for the next tick arriving before the current one is taken.
inline constexpr int kPerUavDepth = 2;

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

/// Asserts the liveliness of MANUAL_BY_TOPIC writers from its own thread while the process
/// is alive but not writing. Writers that wrote (note_write) within the last period are
/// skipped: a lockstep run at tick rate > 1/period costs no liveliness traffic at all.
/// Thread-safe. remove() a writer (or destroy the keeper) BEFORE deleting the writer.
class LivelinessKeeper {
 public:
  /// Asserts writers silent for `period_s` (> 0; use lease x kLivelinessPeriodFraction).
  explicit LivelinessKeeper(double period_s = kLivelinessAnnouncementS);
  ~LivelinessKeeper();
  LivelinessKeeper(const LivelinessKeeper&) = delete;
  LivelinessKeeper& operator=(const LivelinessKeeper&) = delete;

  void add(eprosima::fastdds::dds::DataWriter* writer);
  void remove(eprosima::fastdds::dds::DataWriter* writer);
  /// Optional: tell the keeper `writer` just wrote (the write asserted liveliness).
  void note_write(eprosima::fastdds::dds::DataWriter* writer);
  /// Explicit assertions sent so far (for tests / measurements).
  std::uint64_t assertions() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The partition of UAV `recipient_id`'s Pose reader: "swarm/pose/to/<id>". A Pose writer
/// reaches exactly the agents whose partitions its publisher lists.
std::string pose_partition(int recipient_id);

/// UavState of one UAV: topic "swarm/uav_state/<id>" (type and QoS of kUavState).
std::string uav_state_topic_name(int uav_id);
eprosima::fastdds::dds::Topic* get_uav_state_topic(
    eprosima::fastdds::dds::DomainParticipant& participant, int uav_id, const QosSizing& sizing);

}  // namespace swarm::middleware
