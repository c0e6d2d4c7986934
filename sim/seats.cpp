#include "sim/seats.hpp"

#include <algorithm>

namespace swarm {

Seats::Seats(std::size_t count, double loss_confirm_s)
    : seats_(count), loss_confirm_s_(loss_confirm_s) {}

Seats::Event Seats::on_ready(std::size_t i, const OwnerKey& who, Clock::time_point now) {
  Seat& seat = seats_[i];
  if (seat.ready) return who != seat.owner ? Event::kSecondClaim : Event::kNone;
  if (holds_other_seat(i, who)) return Event::kOtherSeat;
  const bool was_owned = seat.owner != OwnerKey{};
  seat.ready = true;
  seat.lost_by_lease = false;
  seat.lease_expired_at.reset();
  seat.owner = who;
  seat.rejoin_pending = was_owned && !seat.lost_pending;  // a loss not yet applied: none
  seat.lost_pending = false;
  seat.last_control = now;
  return Event::kReady;
}

Seats::Event Seats::on_leaving(std::size_t i, const OwnerKey& who) {
  Seat& seat = seats_[i];
  if (!seat.ready || who != seat.owner) return Event::kNone;
  seat.ready = false;
  seat.lost_pending = true;
  return Event::kLeaving;
}

std::vector<Seats::SeatEvent> Seats::on_lease_change(const OwnerKey& who, int not_alive_count_change,
                                                     int alive_count_change, Clock::time_point now) {
  std::vector<SeatEvent> events;
  for (std::size_t i = 0; i < seats_.size(); ++i) {
    Seat& seat = seats_[i];
    if (seat.owner != who) continue;
    const bool gone = not_alive_count_change > 0 || (alive_count_change < 0 && not_alive_count_change == 0);
    if (gone && seat.ready) {
      if (!seat.lease_expired_at) seat.lease_expired_at = now;
    } else if (alive_count_change > 0 && seat.lease_expired_at) {
      // Back before the loss was confirmed: a starved process, not a dead one.
      seat.lease_expired_at.reset();
      ++lease_flaps_;
      events.push_back({i, Event::kLeaseFlap});
    } else if (alive_count_change > 0 && !seat.ready && seat.lost_by_lease) {
      // The agent was starved, not dead: it takes part again from the next tick, like a
      // rejoining agent. Loss not yet applied: as if it never happened. Applied: rejoin.
      seat.ready = true;
      seat.lost_by_lease = false;
      seat.rejoin_pending = !seat.lost_pending;
      seat.lost_pending = false;
      events.push_back({i, Event::kAliveAgain});
    }
  }
  return events;
}

std::vector<Seats::SeatEvent> Seats::confirm_losses(Clock::time_point now) {
  std::vector<SeatEvent> events;
  for (std::size_t i = 0; i < seats_.size(); ++i) {
    Seat& seat = seats_[i];
    if (!seat.lease_expired_at ||
        std::chrono::duration<double>(now - *seat.lease_expired_at).count() < loss_confirm_s_) {
      continue;
    }
    seat.lease_expired_at.reset();
    if (!seat.ready) continue;
    seat.ready = false;
    seat.lost_pending = true;
    seat.lost_by_lease = true;
    events.push_back({i, Event::kLost});
  }
  return events;
}

double Seats::silent_s(std::size_t i, Clock::time_point now) const {
  return std::chrono::duration<double>(now - seats_[i].last_control).count();
}

std::vector<std::size_t> Seats::take_losses() {
  std::vector<std::size_t> lost;
  for (std::size_t i = 0; i < seats_.size(); ++i) {
    if (!seats_[i].lost_pending) continue;
    seats_[i].lost_pending = false;
    lost.push_back(i);
  }
  return lost;
}

std::vector<std::size_t> Seats::take_rejoins() {
  std::vector<std::size_t> rejoined;
  for (std::size_t i = 0; i < seats_.size(); ++i) {
    if (!seats_[i].rejoin_pending || !seats_[i].ready) continue;
    seats_[i].rejoin_pending = false;
    rejoined.push_back(i);
  }
  return rejoined;
}

// A participant flies one UAV: it holds a seat it is the ready owner of, or one lost by its
// lease (which may come back).
bool Seats::holds_other_seat(std::size_t i, const OwnerKey& who) const {
  for (std::size_t j = 0; j < seats_.size(); ++j) {
    const Seat& s = seats_[j];
    if (j != i && s.owner == who && (s.ready || s.lost_by_lease)) return true;
  }
  return false;
}

bool Seats::all_ready() const {
  return std::all_of(seats_.begin(), seats_.end(), [](const Seat& s) { return s.ready; });
}

}  // namespace swarm
