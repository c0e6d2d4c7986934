#pragma once
// THE size limits of dds-swarm: how large a run, a scenario and a wire sample may be.
// idl/swarm_msgs.idl bounds every sequence and string with the same numbers (its consts
// MAX_UAVS, MAX_TARGETS, MAX_SCENARIO_TEXT, MAX_NAME, MAX_MODE); middleware/conversions.cpp
// static_asserts that both agree. docs/scenarios.md ("Limits") lists them.
//
// A distributed run (one process per UAV: swarm-sim, swarm-agent, `swarm run`, compose)
// is bounded by the wire; the in-process path only by kMaxTicks, kMinDt and kMaxFileBytes.

#include <cstddef>
#include <cstdint>

namespace swarm::limits {

/// UAVs of a distributed run: ids in one TickInfo roster / RunStatus list.
inline constexpr int kMaxUavs = 1024;
/// Targets of a distributed run: entries of one distance row.
inline constexpr int kMaxTargets = 64;
/// Bytes of the scenario text a sim sends (ScenarioInfo.scenario_yaml).
inline constexpr std::size_t kMaxScenarioText = 262144;
/// Characters of a scenario name on the wire.
inline constexpr std::size_t kMaxName = 256;
/// Characters of a run-mode name on the wire ("lockstep" | "realtime").
inline constexpr std::size_t kMaxMode = 16;

/// Ticks of any run: round(t_end / dt) + 1 <= kMaxTicks.
inline constexpr std::int64_t kMaxTicks = 10'000'000;
/// Smallest time step [s].
inline constexpr double kMinDt = 1e-4;
/// Bytes of a scenario file read from disk.
inline constexpr std::size_t kMaxFileBytes = 64u * 1024u * 1024u;

}  // namespace swarm::limits
