#pragma once
// Inter-UAV repulsion Fr of MODEL.md §4 (paper eq. 12 and section III-C).
//
//   gaussian3d: Fr_i = Σ_{j≠i} κ exp(-‖p_i - p_j‖² / (2 rs²)) (Γ_i - Γ_j + Ψ_ij)
//   altitude:   Fr_i = Σ_{j≠i, ‖p_i - p_j‖ < S} κ exp(-(rz_i - rz_j)² / (2 rs²)) (Γ_i - Γ_j + Ψ_ij)
//   Ψ_ij = Ψ (psi_mode paper) or ±Ψ with + when id_i < id_j (psi_mode antisymmetric).
//
// Neighbour terms are summed in increasing id order in every path (in-process simulator and
// distributed agents), so both add the same numbers in the same order.

#include <Eigen/Core>
#include <span>

namespace swarm {

enum class RepulsionProfile { kNone, kGaussian3d, kAltitude };
enum class PsiMode { kPaper, kAntisymmetric };

struct RepulsionParams {
  RepulsionProfile profile = RepulsionProfile::kNone;
  double kappa = 0.0;                             ///< [1/s^2] gain κ
  double rs = 1.0;                                ///< [m] length scale, > 0
  Eigen::Vector3d psi = Eigen::Vector3d::Zero();  ///< [m] offset Ψ
  PsiMode psi_mode = PsiMode::kPaper;
  double S = 0.0;                                 ///< [m] altitude-profile range
};

/// The Gaussian profile is cut at kGaussianCutoffScale · rs: there exp(-d²/(2 rs²)) =
/// exp(-40.5) ≈ 2.6e-18 of its peak, so a culled sum equals the full one to ~1e-16
/// relative. The altitude profile is cut exactly at S.
inline constexpr double kGaussianCutoffScale = 9.0;

/// Range [m] beyond which a neighbour contributes nothing: 0 for none, 9 rs for gaussian3d,
/// S for altitude. Neighbours at distance >= this are skipped by repulsion_force.
double repulsion_cutoff(const RepulsionParams& params);

/// What repulsion needs of a neighbour: id, body position p and footprint Γ.
struct NeighbourBody {
  int id = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< [m] body position
  Eigen::Vector3d gamma = Eigen::Vector3d::Zero();  ///< [m] footprint output Γ
};

/// Fr of UAV `self` [m/s^2] from `neighbours`, which must be sorted by increasing id (the
/// sum runs in their order). Entries with id == self.id and entries at or beyond
/// repulsion_cutoff() are skipped, so any superset of the in-range neighbours gives the
/// same, bit-identical result. Never throws.
Eigen::Vector3d repulsion_force(const NeighbourBody& self, std::span<const NeighbourBody> neighbours,
                                const RepulsionParams& params);

}  // namespace swarm
