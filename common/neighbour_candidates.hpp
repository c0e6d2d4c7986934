#pragma once
// Which UAVs may be repulsion neighbours, judged from footprints alone (what the distance
// table carries), so that agents exchange poses only with UAVs that can matter.
//
// The body lies L = c·rz behind its footprint in the horizontal plane and at the same
// altitude, so ‖p_i - p_j‖ <= ‖Γ_i - Γ_j‖ + L_i + L_j. A pair whose footprints are further
// apart than cut-off + L_i + L_j cannot be within the repulsion cut-off.

#include <Eigen/Core>

namespace swarm {

/// True when UAVs with footprints gamma_a, gamma_b (Γz = altitude) may have bodies closer
/// than `cutoff` [m]; c = cot φ. Symmetric in (a, b) bit for bit, so two agents evaluating it
/// from the same table always agree. Conservative: a small relative margin covers rounding.
/// Always false for cutoff <= 0 (no repulsion).
bool may_be_neighbours(const Eigen::Vector3d& gamma_a, const Eigen::Vector3d& gamma_b, double c,
                       double cutoff);

}  // namespace swarm
