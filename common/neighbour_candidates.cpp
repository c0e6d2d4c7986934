#include "common/neighbour_candidates.hpp"

#include <cmath>

namespace swarm {

bool may_be_neighbours(const Eigen::Vector3d& gamma_a, const Eigen::Vector3d& gamma_b, double c,
                       double cutoff) {
  if (!(cutoff > 0.0)) return false;
  // (a - b)² == (b - a)² exactly and L_a + L_b == L_b + L_a: symmetric bit for bit.
  const double d = (gamma_a - gamma_b).norm();
  const double reach = cutoff + (c * gamma_a.z() + c * gamma_b.z());
  return d < reach * (1.0 + 1e-9) + 1e-9;
}

}  // namespace swarm
