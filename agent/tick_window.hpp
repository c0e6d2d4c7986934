#pragma once
// Which ticks an agent accepts per-tick samples (rows, poses) for — pure logic, no DDS.
//
// Inputs: the sample's tick and what the agent knows: the tick it works on, the newest
// tick the sim announced (TickInfo), whether it has been in a tick's roster yet, the mode.
// Output:
//   kOk      use it now: the current tick, or up to one tick ahead of the newest announced
//            one (a peer may already be one tick on);
//   kEarly   keep it until the sim announces its tick, then classify it again: topics are
//            not ordered, so a row can overtake the TickInfo of its tick. Up to
//            kEarlyWindowTicks ahead — or any distance while the agent has not yet been in
//            a roster, because a (re)joining agent's newest TickInfo can be far behind the
//            swarm (a TickInfo reader that matched mid-run gets nothing while the sim writes
//            flat out: docs/protocol.md "Late joiners");
//   kStale   lockstep, older than the current tick: never used;
//   kFuture  too far ahead to be real (a rogue or broken peer);
//   kInvalid negative tick.
// Realtime accepts older samples (the newest one per UAV is kept by the caller).

#include <cstdint>

namespace swarm::middleware {

enum class TickVerdict { kOk, kEarly, kStale, kFuture, kInvalid };

struct TickWindow {
  std::int64_t current_tick = -1;    ///< tick being worked on (-1: none yet)
  std::int64_t announced_tick = -1;  ///< newest tick the sim announced (-1: none yet)
  bool in_swarm = false;             ///< the agent has been in a tick's roster
  bool lockstep = true;

  static constexpr std::int64_t kEarlyWindowTicks = 64;

  /// Never throws; no overflow for any tick (arithmetic saturates at INT64_MAX).
  TickVerdict classify(std::int64_t tick) const;
  /// The newest tick whose samples are kOk now (kept kEarly samples up to it are due).
  std::int64_t newest_usable() const;
};

}  // namespace swarm::middleware
