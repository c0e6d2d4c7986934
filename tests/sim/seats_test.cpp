// Seats: READY / LEAVING / lease expiry with loss confirmation / flaps / rejoin bookkeeping.
#include "sim/seats.hpp"

#include <gtest/gtest.h>

namespace swarm {
namespace {

using Clock = Seats::Clock;
using namespace std::chrono_literals;

const OwnerKey kA{1};
const OwnerKey kB{2};
const Clock::time_point t0{};

std::vector<std::size_t> lost_seats(const std::vector<Seats::SeatEvent>& events) {
  std::vector<std::size_t> out;
  for (const auto& e : events) {
    if (e.event == Seats::Event::kLost) out.push_back(e.seat);
  }
  return out;
}

TEST(Seats, AllReadyOnceEverySeatHasAnAgent) {
  Seats s(2, 0.3);
  EXPECT_FALSE(s.all_ready());
  EXPECT_EQ(s.on_ready(0, kA, t0), Seats::Event::kReady);
  EXPECT_FALSE(s.all_ready());
  EXPECT_EQ(s.on_ready(1, kB, t0), Seats::Event::kReady);
  EXPECT_TRUE(s.all_ready());
  EXPECT_TRUE(s.owned_by(0, kA));
  EXPECT_FALSE(s.owned_by(0, kB));
  EXPECT_TRUE(s.take_rejoins().empty());  // a first join is not a rejoin
}

TEST(Seats, ASecondClaimOnAnOwnedSeatIsRefused) {
  Seats s(1, 0.3);
  s.on_ready(0, kA, t0);
  EXPECT_EQ(s.on_ready(0, kB, t0), Seats::Event::kSecondClaim);
  EXPECT_EQ(s.on_ready(0, kA, t0), Seats::Event::kNone);  // the owner again: nothing new
  EXPECT_TRUE(s.owned_by(0, kA));
}

// A participant flies one UAV: a stranger cannot take every free seat (docs/trust.md).
TEST(Seats, OneSeatPerParticipant) {
  Seats s(3, 0.3);
  EXPECT_EQ(s.on_ready(0, kA, t0), Seats::Event::kReady);
  EXPECT_EQ(s.on_ready(1, kA, t0), Seats::Event::kOtherSeat);
  EXPECT_FALSE(s.ready(1));
  EXPECT_EQ(s.on_ready(1, kB, t0), Seats::Event::kReady);
  // Lost by its lease it may come back: still its one seat.
  s.on_lease_change(kA, 1, 0, t0 + 1s);
  s.confirm_losses(t0 + 2s);
  EXPECT_EQ(s.on_ready(2, kA, t0 + 2s), Seats::Event::kOtherSeat);
  EXPECT_EQ(s.owner(1), kB);
}

// A writer deleted while alive (its participant left) counts as an expiry (alive -1,
// not alive 0); one that goes after it expired changes nothing more.
TEST(Seats, AWriterThatGoesWhileAliveIsALossOnceConfirmed) {
  Seats s(1, 0.3);
  s.on_ready(0, kA, t0);
  EXPECT_TRUE(s.on_lease_change(kA, 0, -1, t0 + 1s).empty());
  EXPECT_EQ(lost_seats(s.confirm_losses(t0 + 1s + 300ms)), std::vector<std::size_t>{0});
  EXPECT_TRUE(s.on_lease_change(kA, -1, 0, t0 + 2s).empty());
  EXPECT_FALSE(s.ready(0));
}

// A claim that lapsed before tick 0 (a stranger's READY, then silence): the seat is free for
// the real agent, and the run records neither a loss nor a rejoin.
TEST(Seats, ASeatLostAndRetakenBeforeTheLossIsAppliedIsNoLoss) {
  Seats s(1, 0.3);
  s.on_ready(0, kA, t0);
  s.on_lease_change(kA, 1, 0, t0 + 1s);
  EXPECT_EQ(lost_seats(s.confirm_losses(t0 + 2s)), std::vector<std::size_t>{0});
  EXPECT_EQ(s.on_ready(0, kB, t0 + 3s), Seats::Event::kReady);
  EXPECT_TRUE(s.take_losses().empty());
  EXPECT_TRUE(s.take_rejoins().empty());
  EXPECT_TRUE(s.owned_by(0, kB));
}

TEST(Seats, LeavingIsAPendingLossAndANewAgentRejoins) {
  Seats s(1, 0.3);
  s.on_ready(0, kA, t0);
  EXPECT_EQ(s.on_leaving(0, kB), Seats::Event::kNone);  // not the owner
  EXPECT_EQ(s.on_leaving(0, kA), Seats::Event::kLeaving);
  EXPECT_FALSE(s.ready(0));
  EXPECT_EQ(s.take_losses(), std::vector<std::size_t>{0});
  EXPECT_TRUE(s.take_losses().empty());
  EXPECT_EQ(s.on_ready(0, kB, t0 + 2s), Seats::Event::kReady);
  EXPECT_EQ(s.take_rejoins(), std::vector<std::size_t>{0});
  EXPECT_TRUE(s.owned_by(0, kB));
}

TEST(Seats, ALeaseExpiryIsALossOnlyOnceConfirmed) {
  Seats s(2, 0.3);
  s.on_ready(0, kA, t0);
  s.on_ready(1, kB, t0);
  s.note_control(0, t0 + 1s);
  EXPECT_TRUE(s.on_lease_change(kA, 1, 0, t0 + 2s).empty());
  EXPECT_TRUE(lost_seats(s.confirm_losses(t0 + 2s + 200ms)).empty());
  EXPECT_TRUE(s.ready(0));
  EXPECT_EQ(lost_seats(s.confirm_losses(t0 + 2s + 300ms)), std::vector<std::size_t>{0});
  EXPECT_FALSE(s.ready(0));
  EXPECT_TRUE(s.ready(1));
  EXPECT_DOUBLE_EQ(s.silent_s(0, t0 + 2s + 300ms), 1.3);
  EXPECT_EQ(s.take_losses(), std::vector<std::size_t>{0});
}

TEST(Seats, ALeaseBackBeforeConfirmationIsAFlap) {
  Seats s(1, 0.3);
  s.on_ready(0, kA, t0);
  s.on_lease_change(kA, 1, 0, t0 + 1s);
  const auto events = s.on_lease_change(kA, 0, 1, t0 + 1s + 100ms);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].event, Seats::Event::kLeaseFlap);
  EXPECT_EQ(s.lease_flaps(), 1u);
  EXPECT_TRUE(s.confirm_losses(t0 + 5s).empty());
  EXPECT_TRUE(s.ready(0));
}

TEST(Seats, ALeaseBackAfterAnAppliedLossRejoins) {
  Seats s(1, 0.3);
  s.on_ready(0, kA, t0);
  s.on_lease_change(kA, 1, 0, t0 + 1s);
  s.confirm_losses(t0 + 2s);
  EXPECT_EQ(s.take_losses().size(), 1u);  // applied by the sim
  const auto events = s.on_lease_change(kA, 0, 1, t0 + 3s);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].event, Seats::Event::kAliveAgain);
  EXPECT_TRUE(s.ready(0));
  EXPECT_EQ(s.take_rejoins(), std::vector<std::size_t>{0});
}

TEST(Seats, ALeaseBackBeforeTheLossIsAppliedUndoesIt) {
  Seats s(1, 0.3);
  s.on_ready(0, kA, t0);
  s.on_lease_change(kA, 1, 0, t0 + 1s);
  s.confirm_losses(t0 + 2s);
  s.on_lease_change(kA, 0, 1, t0 + 2s + 10ms);
  EXPECT_TRUE(s.ready(0));
  EXPECT_TRUE(s.take_losses().empty());
  EXPECT_TRUE(s.take_rejoins().empty());
}

TEST(Seats, OtherParticipantsLeasesDoNotTouchASeat) {
  Seats s(1, 0.3);
  s.on_ready(0, kA, t0);
  s.on_lease_change(kB, 1, 0, t0 + 1s);
  EXPECT_TRUE(s.confirm_losses(t0 + 5s).empty());
}

}  // namespace
}  // namespace swarm
