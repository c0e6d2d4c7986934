#include "allocator/assignment_digest.hpp"

namespace swarm {

std::uint64_t assignment_digest(const Assignment& assignment) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::int64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= static_cast<std::uint64_t>(v >> (8 * i)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  for (const auto& e : assignment.entries) {
    mix(e.uav_id);
    mix(e.target_index);
  }
  return h;
}

}  // namespace swarm
