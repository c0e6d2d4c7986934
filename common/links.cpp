#include "common/links.hpp"

#include <cmath>

namespace swarm {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace

double link_draw(std::uint64_t seed, int sender, int receiver, std::int64_t send_tick,
                 LinkKind kind) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(sender)));
  h = splitmix64(h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(receiver)));
  h = splitmix64(h ^ static_cast<std::uint64_t>(send_tick));
  h = splitmix64(h ^ static_cast<std::uint64_t>(kind));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

bool LinkModel::survives(int sender, int receiver, std::int64_t send_tick, LinkKind kind) const {
  if (p_.loss <= 0.0) return true;
  return !(link_draw(p_.seed, sender, receiver, send_tick, kind) < p_.loss);
}

bool LinkModel::in_range(const Eigen::Vector3d& p_sender, const Eigen::Vector3d& p_receiver) const {
  if (std::isinf(p_.range_m)) return true;
  return (p_sender - p_receiver).norm() <= p_.range_m;
}

std::int64_t age_limit_ticks(double row_age_limit, double dt) {
  return std::llround(row_age_limit / dt);
}

}  // namespace swarm
