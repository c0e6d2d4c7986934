#include "agent/tick_window.hpp"

#include <algorithm>

namespace swarm::middleware {

TickVerdict TickWindow::classify(std::int64_t tick) const {
  if (tick < 0) return TickVerdict::kInvalid;
  if (current_tick < 0 && announced_tick < 0) return TickVerdict::kOk;  // nothing to compare
  if (lockstep && tick < current_tick) return TickVerdict::kStale;
  // Measured from the announcement, not from the agent's own tick: a rejoining agent
  // catching up must still accept the rows of the tick the swarm is at.
  const std::int64_t newest = newest_usable();
  if (tick > newest + kEarlyWindowTicks && in_swarm) return TickVerdict::kFuture;
  return tick > newest ? TickVerdict::kEarly : TickVerdict::kOk;
}

std::int64_t TickWindow::newest_usable() const {
  return std::max(current_tick, announced_tick) + 1;
}

}  // namespace swarm::middleware
