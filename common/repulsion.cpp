#include "common/repulsion.hpp"

#include <cmath>

namespace swarm {

double repulsion_cutoff(const RepulsionParams& params) {
  switch (params.profile) {
    case RepulsionProfile::kNone:
      return 0.0;
    case RepulsionProfile::kGaussian3d:
      return kGaussianCutoffScale * params.rs;
    case RepulsionProfile::kAltitude:
      return params.S;
  }
  return 0.0;
}

Eigen::Vector3d repulsion_force(const NeighbourBody& self, std::span<const NeighbourBody> neighbours,
                                const RepulsionParams& params) {
  Eigen::Vector3d fr = Eigen::Vector3d::Zero();
  if (params.profile == RepulsionProfile::kNone || params.kappa == 0.0) return fr;
  const double cutoff = repulsion_cutoff(params);
  const double cutoff2 = cutoff * cutoff;
  const double two_rs2 = 2.0 * params.rs * params.rs;
  for (const NeighbourBody& nb : neighbours) {
    if (nb.id == self.id) continue;
    const Eigen::Vector3d dp = self.p - nb.p;
    const double d2 = dp.squaredNorm();
    if (!(d2 < cutoff2)) continue;
    const double dz = self.p.z() - nb.p.z();
    const double weight = params.profile == RepulsionProfile::kGaussian3d
                              ? std::exp(-d2 / two_rs2)
                              : std::exp(-(dz * dz) / two_rs2);
    const double psi_sign =
        (params.psi_mode == PsiMode::kAntisymmetric && self.id > nb.id) ? -1.0 : 1.0;
    fr += (params.kappa * weight) * (self.gamma - nb.gamma + psi_sign * params.psi);
  }
  return fr;
}

}  // namespace swarm
