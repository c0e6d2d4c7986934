#pragma once
// A bounded wait: poll a condition until it holds or a deadline passes. Never an unbounded
// loop, never a bare sleep standing in for a condition.

#include <chrono>
#include <functional>

namespace swarm::testing {

/// Evaluates `condition` until it returns true or `timeout` (measured on the steady clock
/// from the call) has passed, sleeping `poll` between evaluations. The condition is always
/// evaluated at least once, and once more at the deadline. Returns true if it held, false on
/// timeout. Exceptions from `condition` propagate. Throws std::invalid_argument for a
/// negative timeout or a poll interval <= 0.
bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout,
                std::chrono::milliseconds poll = std::chrono::milliseconds(10));

}  // namespace swarm::testing
