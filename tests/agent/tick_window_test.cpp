// TickWindow: which ticks a row or pose is accepted, kept for later or refused for.
#include "agent/tick_window.hpp"

#include <limits>

#include <gtest/gtest.h>

namespace swarm::middleware {
namespace {

TickWindow running_at(std::int64_t k) {
  TickWindow w;
  w.current_tick = k;
  w.announced_tick = k;
  w.in_swarm = true;
  return w;
}

TEST(TickWindow, BeforeAnythingIsKnownEverySaneTickIsUsable) {
  const TickWindow w;
  EXPECT_EQ(w.classify(0), TickVerdict::kOk);
  EXPECT_EQ(w.classify(5000), TickVerdict::kOk);
  EXPECT_EQ(w.classify(-1), TickVerdict::kInvalid);
}

TEST(TickWindow, TheCurrentAndTheNextTickAreUsable) {
  const TickWindow w = running_at(100);
  EXPECT_EQ(w.classify(100), TickVerdict::kOk);
  EXPECT_EQ(w.classify(101), TickVerdict::kOk);
  EXPECT_EQ(w.newest_usable(), 101);
}

TEST(TickWindow, LockstepRefusesStaleTicksRealtimeDoesNot) {
  TickWindow w = running_at(100);
  EXPECT_EQ(w.classify(99), TickVerdict::kStale);
  w.lockstep = false;
  EXPECT_EQ(w.classify(99), TickVerdict::kOk);
}

TEST(TickWindow, AheadOfTheAnnouncementIsKeptUpToTheWindowThenFuture) {
  const TickWindow w = running_at(100);
  EXPECT_EQ(w.classify(102), TickVerdict::kEarly);
  EXPECT_EQ(w.classify(101 + TickWindow::kEarlyWindowTicks), TickVerdict::kEarly);
  EXPECT_EQ(w.classify(102 + TickWindow::kEarlyWindowTicks), TickVerdict::kFuture);
  EXPECT_EQ(w.classify(1100), TickVerdict::kFuture);  // the wire test's k + 1000
}

// A rejoining agent catching up: its own tick lags, the sim has announced a newer one.
TEST(TickWindow, TheWindowFollowsTheAnnouncementNotTheAgentsOwnTick) {
  TickWindow w = running_at(100);
  w.announced_tick = 300;
  EXPECT_EQ(w.classify(300), TickVerdict::kOk);
  EXPECT_EQ(w.classify(301), TickVerdict::kOk);
  EXPECT_EQ(w.classify(350), TickVerdict::kEarly);
}

// Seen under load: the restarted agent's newest TickInfo was ~2150 (its TickInfo reader had
// matched mid-run and got nothing more) while the rows of the swarm's tick 2219-2220 came.
// Refused as future, they stalled the rejoin tick for good.
TEST(TickWindow, BeforeItsFirstRosterAJoinerKeepsRowsFarAhead) {
  TickWindow w;
  w.current_tick = 2150;
  w.announced_tick = 2150;
  w.in_swarm = false;
  EXPECT_EQ(w.classify(2220), TickVerdict::kEarly);
  EXPECT_EQ(w.classify(2149), TickVerdict::kStale);  // older than its tick: never needed
  w.in_swarm = true;
  EXPECT_EQ(w.classify(2220), TickVerdict::kFuture);
}

// A stranger's TickInfo or row with tick INT64_MAX: classified, no signed overflow (the
// saturating window is checked under UBSan: -fsanitize=signed-integer-overflow).
TEST(TickWindow, HugeTicksDoNotOverflow) {
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  TickWindow w;
  w.current_tick = 10;
  w.announced_tick = kMax;
  w.in_swarm = true;
  EXPECT_EQ(w.newest_usable(), kMax);
  EXPECT_EQ(w.classify(kMax), TickVerdict::kOk);
  w.announced_tick = kMax - 1;
  EXPECT_EQ(w.classify(kMax), TickVerdict::kOk);
  w.announced_tick = 10;
  EXPECT_EQ(w.classify(kMax), TickVerdict::kFuture);
  w.current_tick = kMax;
  EXPECT_EQ(w.classify(kMax), TickVerdict::kOk);
  EXPECT_EQ(w.classify(5), TickVerdict::kStale);
}

}  // namespace
}  // namespace swarm::middleware
