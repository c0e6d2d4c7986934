#pragma once
// A fingerprint of an assignment, so that processes can compare their assignments by one
// number (the sim checks every agent's against its own central one).

#include <cstdint>

#include "allocator/assignment.hpp"

namespace swarm {

/// FNV-1a over (uav_id, target_index) of every entry, in entry order: equal assignments give
/// equal digests (and different ones, different digests but for hash collisions).
std::uint64_t assignment_digest(const Assignment& assignment);

}  // namespace swarm
