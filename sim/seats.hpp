#pragma once
// Seats: the sim's bookkeeping of which agent flies which UAV — pure logic, no DDS, not
// thread-safe (the caller serialises calls). One seat per scenario UAV (index = plant index).
//
// An agent takes a seat with READY (its participant becomes the owner; one seat per
// participant) and leaves it with LEAVING, or when the liveliness of one of its writers
// (Control, AgentStatus) expires — or the writer goes, with its participant — and stays so
// for loss_confirm_s (a lease that comes back sooner is a "flap": a starved process, not a
// dead one). A seat lost before the sim applied the loss (e.g. while gathering) and taken
// by a new READY is as if never lost. A lost
// seat's vehicle is frozen; a new READY (or the old owner's lease coming back) rejoins it.
// Losses and rejoins are pending until the sim applies them at a tick (take_losses,
// take_rejoins). Times are steady_clock time points passed in; nothing here reads a clock.
// Never throws (except std::bad_alloc); seat indices must be < size().

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace swarm {

/// A DDS participant's identity (its 12-byte GUID prefix); all zero = nobody.
using OwnerKey = std::array<std::uint8_t, 12>;

class Seats {
 public:
  using Clock = std::chrono::steady_clock;

  enum class Event {
    kNone,
    kReady,        ///< a READY agent took the seat (first join or rejoin)
    kSecondClaim,  ///< READY from another participant while the seat is owned: refused
    kOtherSeat,    ///< READY from a participant that holds another seat: refused
    kLeaving,      ///< the owner said LEAVING: lost (pending)
    kLeaseFlap,    ///< the owner's lease expired and came back before the loss was confirmed
    kAliveAgain,   ///< the owner's lease came back after the loss: it flies again
    kLost,         ///< the owner's lease stayed expired loss_confirm_s: lost (pending)
  };
  struct SeatEvent {
    std::size_t seat;
    Event event;
  };

  /// `count` seats; a lease expiry is a loss once it is `loss_confirm_s` [s] old.
  Seats(std::size_t count, double loss_confirm_s);

  std::size_t size() const { return seats_.size(); }
  double loss_confirm_s() const { return loss_confirm_s_; }

  Event on_ready(std::size_t seat, const OwnerKey& who, Clock::time_point now);
  Event on_leaving(std::size_t seat, const OwnerKey& who);
  /// A liveliness change of a writer (Control, AgentStatus) of participant `who` (Fast DDS
  /// LivelinessChangedStatus counts; a writer that goes while alive: alive -1, not alive 0):
  /// events of the seats it owns.
  std::vector<SeatEvent> on_lease_change(const OwnerKey& who, int not_alive_count_change,
                                         int alive_count_change, Clock::time_point now);
  /// Lease expiries older than loss_confirm_s become losses (events kLost).
  std::vector<SeatEvent> confirm_losses(Clock::time_point now);

  /// A Control came from the seat's owner at `now` (its silence is measured from there).
  void note_control(std::size_t seat, Clock::time_point now) { seats_[seat].last_control = now; }
  /// [s] since the seat's last Control (or its READY).
  double silent_s(std::size_t seat, Clock::time_point now) const;

  /// Seats whose loss is pending, ascending; their pending flag is cleared.
  std::vector<std::size_t> take_losses();
  /// Ready seats whose rejoin is pending, ascending; their pending flag is cleared.
  std::vector<std::size_t> take_rejoins();

  bool ready(std::size_t seat) const { return seats_[seat].ready; }
  /// True when `who` is the seat's owner and the seat is ready.
  bool owned_by(std::size_t seat, const OwnerKey& who) const {
    return seats_[seat].ready && seats_[seat].owner == who;
  }
  bool all_ready() const;
  /// The seat's owner (all zero: never taken).
  const OwnerKey& owner(std::size_t seat) const { return seats_[seat].owner; }
  std::uint64_t lease_flaps() const { return lease_flaps_; }

 private:
  struct Seat {
    bool ready = false;           // a READY agent owns this UAV
    OwnerKey owner{};             // its participant
    bool lost_pending = false;    // owner vanished; the sim applies it at a tick
    bool rejoin_pending = false;  // a new owner is READY for a lost vehicle
    bool lost_by_lease = false;   // lost because its Control lease expired
    std::optional<Clock::time_point> lease_expired_at;  // expired and not back since
    Clock::time_point last_control{};
  };
  bool holds_other_seat(std::size_t seat, const OwnerKey& who) const;

  std::vector<Seat> seats_;
  double loss_confirm_s_;
  std::uint64_t lease_flaps_ = 0;
};

}  // namespace swarm
