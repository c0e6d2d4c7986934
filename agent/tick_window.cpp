#include "agent/tick_window.hpp"

#include <algorithm>
#include <limits>

namespace swarm::middleware {

namespace {

// a + b for b >= 0, saturating at INT64_MAX (a tick of INT64_MAX must not overflow).
std::int64_t saturating_add(std::int64_t a, std::int64_t b) {
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  return a > kMax - b ? kMax : a + b;
}

}  // namespace

TickVerdict TickWindow::classify(std::int64_t tick) const {
  if (tick < 0) return TickVerdict::kInvalid;
  if (current_tick < 0 && announced_tick < 0) return TickVerdict::kOk;  // nothing to compare
  if (lockstep && tick < current_tick) return TickVerdict::kStale;
  // Measured from the announcement, not from the agent's own tick: a rejoining agent
  // catching up must still accept the rows of the tick the swarm is at.
  const std::int64_t newest = newest_usable();
  if (tick > saturating_add(newest, kEarlyWindowTicks) && in_swarm) return TickVerdict::kFuture;
  return tick > newest ? TickVerdict::kEarly : TickVerdict::kOk;
}

std::int64_t TickWindow::newest_usable() const {
  return saturating_add(std::max(current_tick, announced_tick), 1);
}

}  // namespace swarm::middleware
