#pragma once
// How the QoS of every topic is sized to a run: the run mode, the liveliness lease and the
// reliable writers' heartbeat period as functions of the swarm size and mode (no Fast DDS).
// The figures behind them: docs/network.md "Lease and heartbeat sizing".

#include <string_view>

namespace swarm::middleware {

enum class RunMode {
  kLockstep,  ///< every sample of every tick is needed: RELIABLE everywhere
  kRealtime,  ///< only the latest matters: Pose / TargetDistances / UavState BEST_EFFORT
};
/// "lockstep" | "realtime" (the ScenarioInfo::mode strings); throws std::invalid_argument.
RunMode parse_run_mode(std::string_view s);
std::string_view to_string(RunMode m);

/// Death detection: the writers of TickInfo (sim), Control and AgentStatus (agents) offer a
/// MANUAL_BY_TOPIC liveliness lease; every write() asserts it and a LivelinessKeeper asserts
/// writers that stayed silent for lease x kLivelinessPeriodFraction. A reader sees a writer
/// die within [lease - period, lease] (docs/protocol.md "Liveliness").
inline constexpr double kLivelinessLeaseS = 0.5;          ///< [s] lease of swarms <= 15 UAVs
inline constexpr double kLivelinessAnnouncementS = 0.05;  ///< [s] keeper period at that lease
/// Keeper period / lease: about ten assertions per lease, so that a live writer's lease
/// expires under datagram loss p only if ~10 assertions in a row are lost (p^10: 1e-7 at
/// 20 %; at three per lease, 20 % loss made N = 30 lockstep agents "lost" and changed the
/// trajectory: BENCHMARKS.md "Loss").
inline constexpr double kLivelinessPeriodFraction = kLivelinessAnnouncementS / kLivelinessLeaseS;

/// [s] Liveliness lease of a swarm of `num_uavs`: kLivelinessLeaseS up to 15 UAVs, then
/// num_uavs / 30 (1 s at 30, 2 s at 60). Chosen by the sim, published in ScenarioInfo.
double liveliness_lease_for(int num_uavs);

/// Reliable writers' heartbeat period H: how soon a lost sample is repaired (its reader
/// answers the next heartbeat with a NACK; nack and heartbeat response delays are 0), and,
/// as long as a writer has unacknowledged samples, one heartbeat + ACKNACK per matched reader
/// per H. Docs: protocol.md "Acknowledgements", BENCHMARKS.md "Loss".
/// Lockstep: H = max(floor, N^2 x kLockstepHeartbeatPerPairS) — about the length of a
/// lossless tick (which grows as N^2): on loopback 5 ms up to 7 UAVs, 10 ms at 10, 90 ms at
/// 30, 1 s at 100. Over a real interface (containers, hosts) the floor is 0.1 s: every
/// heartbeat of a writer whose history has a hole carries a GAP over it, which Fast DDS
/// 2.9.1 readers walk sequence number by sequence number, and after an agent restart such a
/// hole grows by a sample per tick (docs/protocol.md "Acknowledgements and repair").
inline constexpr double kLockstepHeartbeatFloorS = 0.005;           ///< [s] loopback
inline constexpr double kLockstepInterfaceHeartbeatFloorS = 0.1;    ///< [s] real interface
inline constexpr double kLockstepHeartbeatPerPairS = 1e-4;          ///< [s] per N^2
/// Realtime: H = kRealtimeHeartbeatS at any N, so that a lost TickInfo or Control is
/// repaired within its 10 ms tick (each sample costs one heartbeat + ACKNACK per reader).
inline constexpr double kRealtimeHeartbeatS = 0.002;         ///< [s]
/// [s] H of a swarm of `num_uavs` (>= 1) in `mode`, over loopback or a real interface.
/// Writer-local: processes need not agree.
double heartbeat_period_for(int num_uavs, RunMode mode = RunMode::kLockstep,
                            bool over_interface = false);

/// Sizes the QoS to the swarm (resource limits replace Fast DDS's max_instances = 10, which
/// silently drops UAVs 11..N). Both ends of a topic must use the same sizing.
struct QosSizing {
  int num_uavs = 1;                ///< UAVs of the scenario (= keyed instances), >= 1
  RunMode mode = RunMode::kLockstep;
  int spare_readers = 8;           ///< extra instances room (unknown ids, monitors, tests)
  /// [s] reliable writers' heartbeat period; 0 (the default): heartbeat_period_for(num_uavs, mode)
  double heartbeat_period_s = 0.0;
  double liveliness_lease_s = kLivelinessLeaseS;  ///< [s] lease of the topics that have one
  bool over_interface = false;  ///< a real interface or an XML profile, not loopback

  /// [s] The period writers use: heartbeat_period_s, or the swarm's if that is 0.
  double heartbeat_period() const {
    return heartbeat_period_s == 0.0 ? heartbeat_period_for(num_uavs, mode, over_interface)
                                     : heartbeat_period_s;
  }
};

/// KEEP_LAST depth per instance of the per-tick topics in lockstep: one tick in flight per
/// UAV, plus one of margin for the next tick arriving before the current one is taken.
inline constexpr int kPerUavDepth = 2;

}  // namespace swarm::middleware
