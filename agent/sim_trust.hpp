#pragma once
// Who speaks for the sim, and whether a TickInfo roster is usable — pure logic, no DDS
// (docs/trust.md). Not thread-safe (the caller serialises calls); never throws.
//
// SimPin: an agent accepts the sim's topics (ScenarioInfo, RunStatus, TickInfo, UavState)
// only from the run's sim participant, pinned once: the writer of the first ScenarioInfo it
// accepts — of the expected run if it was told one (`swarm run` passes --run-id), of any run
// otherwise (a standalone agent pins the first sim it hears and logs which). Verdicts, run
// id first: a sample of another run is kOtherRun (another swarm on the domain: ignored,
// counted apart, not an error); one of this run from any other participant is kNotSim
// (rejected, counted). Before the pin only ScenarioInfo can be judged.
//
// check_roster: a roster is used only if its ids are strictly increasing (sorted, unique),
// every one a scenario UAV, and so at most N of them.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "agent/inbox.hpp"  // SenderKey

namespace swarm::middleware {

enum class SimSource { kAccepted, kOtherRun, kNotSim };

class SimPin {
 public:
  /// `expected_run`: the run the launcher chose (none: the first sim heard).
  explicit SimPin(std::optional<std::uint64_t> expected_run = std::nullopt)
      : expected_(expected_run) {}

  /// A ScenarioInfo of `run_id` from participant `from`. The first of the expected run (any
  /// run without one) pins `from` and is kAccepted; later ones are kAccepted only from the
  /// pinned sim with the pinned run (a repeat).
  SimSource offer_scenario(std::uint64_t run_id, const SenderKey& from);
  /// Any other sim topic's sample (kNotSim before the pin: there is no sim yet).
  SimSource check(std::uint64_t run_id, const SenderKey& from) const;

  bool pinned() const { return sim_.has_value(); }
  std::uint64_t run_id() const { return run_id_; }
  /// The pinned participant (all zero before the pin).
  SenderKey sim() const { return sim_.value_or(SenderKey{}); }

 private:
  std::optional<std::uint64_t> expected_;
  std::optional<SenderKey> sim_;
  std::uint64_t run_id_ = 0;
};

/// A participant's GUID prefix as Fast DDS prints it ("01.0f.a3.…", 12 bytes in hex).
std::string describe(const SenderKey& participant);

/// Per topic of the sim: counts of samples.
struct SimTopicCounts {
  std::uint64_t scenario_info = 0, run_status = 0, tick_info = 0, uav_state = 0;
  std::uint64_t total() const { return scenario_info + run_status + tick_info + uav_state; }
};

enum class RosterCheck { kOk, kNotIncreasing, kUnknownId, kTooLong };
/// The verdict on a roster for a scenario with UAV ids `known_ids`.
RosterCheck check_roster(const std::vector<int>& roster, const std::set<int>& known_ids);
/// The log text ("ok", "roster not strictly increasing", ...).
const char* to_string(RosterCheck check);

}  // namespace swarm::middleware
