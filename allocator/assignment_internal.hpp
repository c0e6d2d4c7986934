#pragma once
// Internal to the allocator: the interchangeable strategies behind assign_greedy, exposed only
// so that tests can check that they agree. Not part of the public interface; callers use
// assign_greedy, which scans and falls back to sorting past a work budget (see assignment.cpp).
// All three have assign_greedy's contract (inputs, result, exceptions) and give its result.

#include <cstddef>
#include <span>

#include "allocator/assignment.hpp"

namespace swarm::internal {

/// Pure scan with a cached best target per inside UAV: O(n M) typical, O(rounds n M) worst.
Assignment assign_greedy_scan(std::span<const DistanceReport> table, int num_targets);

/// Pure sort-and-sweep of all inside (distance, uav id, target index) pairs:
/// O(n M log(n M)) time, O(n M) memory.
Assignment assign_greedy_sort(std::span<const DistanceReport> table, int num_targets);

/// Scan until `scan_budget` work units (cache-entry steps) are spent, then finish the
/// remaining rounds by sort-and-sweep over the still-free pairs. 0 is a pure sort.
Assignment assign_greedy_with_budget(std::span<const DistanceReport> table, int num_targets,
                                     std::size_t scan_budget);

}  // namespace swarm::internal
