// Repulsion of MODEL.md §4: the culled sum equals the full sum, the Ψ-mode symmetries,
// the altitude profile's cut at S, and the grid's completeness and order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/neighbour_grid.hpp"
#include "common/repulsion.hpp"

namespace swarm {
namespace {

RepulsionParams gaussian(PsiMode mode) {
  return RepulsionParams{RepulsionProfile::kGaussian3d, 2.0, 3.0, {1, 1, 1}, mode, 3.0};
}

std::vector<NeighbourBody> random_swarm(int n, double extent, std::mt19937& rng) {
  std::uniform_real_distribution<double> xy(-extent, extent), z(15, 25), off(-2, 2);
  std::vector<NeighbourBody> bodies;
  for (int i = 0; i < n; ++i) {
    NeighbourBody b;
    b.id = 3 * i + 1;  // ids need not be dense
    b.p = {xy(rng), xy(rng), z(rng)};
    b.gamma = b.p + Eigen::Vector3d(off(rng), off(rng), 0);
    b.gamma.z() = b.p.z();
    bodies.push_back(b);
  }
  return bodies;
}

// The paper's formula summed over every other UAV, with no cut-off at all.
Eigen::Vector3d full_gaussian_sum(const NeighbourBody& self, const std::vector<NeighbourBody>& all,
                                  const RepulsionParams& p) {
  Eigen::Vector3d fr = Eigen::Vector3d::Zero();
  for (const auto& nb : all) {
    if (nb.id == self.id) continue;
    const double sign = p.psi_mode == PsiMode::kAntisymmetric && self.id > nb.id ? -1.0 : 1.0;
    fr += p.kappa * std::exp(-(self.p - nb.p).squaredNorm() / (2 * p.rs * p.rs)) *
          (self.gamma - nb.gamma + sign * p.psi);
  }
  return fr;
}

TEST(Repulsion, CulledSumEqualsFullSum) {
  std::mt19937 rng(5);
  for (const PsiMode mode : {PsiMode::kPaper, PsiMode::kAntisymmetric}) {
    const RepulsionParams params = gaussian(mode);
    const auto bodies = random_swarm(600, 120, rng);  // dense enough to have many neighbours
    std::vector<Eigen::Vector3d> positions;
    for (const auto& b : bodies) positions.push_back(b.p);
    NeighbourGrid grid(repulsion_cutoff(params));
    grid.rebuild(positions);
    std::vector<int> candidates;
    std::size_t culled_total = 0;
    for (const auto& self : bodies) {
      grid.query(self.p, repulsion_cutoff(params), candidates);
      std::vector<NeighbourBody> near;
      for (int c : candidates) near.push_back(bodies[static_cast<std::size_t>(c)]);
      culled_total += bodies.size() - near.size();
      const Eigen::Vector3d culled = repulsion_force(self, near, params);
      const Eigen::Vector3d full = full_gaussian_sum(self, bodies, params);
      EXPECT_LE((culled - full).norm(), 1e-12 * std::max(1.0, full.norm()));
    }
    EXPECT_GT(culled_total, bodies.size() * bodies.size() / 2);  // culling did happen
  }
}

TEST(Repulsion, AnySupersetOfNeighboursGivesBitIdenticalResult) {
  std::mt19937 rng(9);
  const RepulsionParams params = gaussian(PsiMode::kPaper);
  const auto bodies = random_swarm(200, 60, rng);
  const NeighbourBody& self = bodies[17];
  std::vector<NeighbourBody> in_range;
  for (const auto& b : bodies) {
    if ((b.p - self.p).norm() < repulsion_cutoff(params)) in_range.push_back(b);
  }
  EXPECT_EQ(repulsion_force(self, in_range, params), repulsion_force(self, bodies, params));
}

TEST(Repulsion, PaperPsiCancelsInPairDifference) {
  // Two UAVs: Fr_1 - Fr_2 = 2 κ w (Γ_1 - Γ_2): Ψ does not push identical UAVs apart.
  const RepulsionParams params = gaussian(PsiMode::kPaper);
  NeighbourBody a{1, {0, 0, 20}, {1, 0.5, 20}}, b{2, {2, 1, 21}, {3, 1.2, 21}};
  const Eigen::Vector3d fa = repulsion_force(a, std::vector{a, b}, params);
  const Eigen::Vector3d fb = repulsion_force(b, std::vector{a, b}, params);
  const double w = std::exp(-(a.p - b.p).squaredNorm() / (2 * 9.0));
  EXPECT_LT(((fa - fb) - 2 * params.kappa * w * (a.gamma - b.gamma)).norm(), 1e-14);
  EXPECT_LT(((fa + fb) - 2 * params.kappa * w * params.psi).norm(), 1e-14);
}

TEST(Repulsion, AntisymmetricPsiGivesOppositeForces) {
  const RepulsionParams params = gaussian(PsiMode::kAntisymmetric);
  NeighbourBody a{4, {0, 0, 20}, {1, 0.5, 20}}, b{9, {2, 1, 21}, {3, 1.2, 21}};
  const Eigen::Vector3d fa = repulsion_force(a, std::vector{a, b}, params);
  const Eigen::Vector3d fb = repulsion_force(b, std::vector{a, b}, params);
  EXPECT_EQ((fa + fb).norm(), 0.0);
  // Identical footprints: the lower id is pushed along +Ψ, the higher along -Ψ.
  b.gamma = a.gamma;
  const Eigen::Vector3d fa2 = repulsion_force(a, std::vector{a, b}, params);
  EXPECT_GT(fa2.dot(params.psi), 0.0);
}

TEST(Repulsion, AltitudeProfileIsCutAtSAndUsesAltitudeDifference) {
  RepulsionParams params{RepulsionProfile::kAltitude, 2.0, 3.0, {1, 1, 1}, PsiMode::kPaper, 3.0};
  NeighbourBody self{1, {0, 0, 20}, {1, 0, 20}};
  NeighbourBody near{2, {1, 1, 21}, {2, 1, 21}};      // ‖dp‖ = √3 < S
  NeighbourBody at_edge{3, {3, 0, 20}, {4, 0, 20}};   // ‖dp‖ = S exactly: excluded
  NeighbourBody far{4, {10, 0, 20}, {11, 0, 20}};
  const std::vector all{self, near, at_edge, far};
  const Eigen::Vector3d fr = repulsion_force(self, all, params);
  const Eigen::Vector3d expected =
      2.0 * std::exp(-1.0 / 18.0) * (self.gamma - near.gamma + params.psi);
  EXPECT_LT((fr - expected).norm(), 1e-15);
}

TEST(Repulsion, NoneIsZero) {
  RepulsionParams params{RepulsionProfile::kNone, 2.0, 3.0, {1, 1, 1}, PsiMode::kPaper, 3.0};
  NeighbourBody a{1, {0, 0, 20}, {1, 0, 20}}, b{2, {0.1, 0, 20}, {1, 0, 20}};
  EXPECT_EQ(repulsion_force(a, std::vector{a, b}, params).norm(), 0.0);
  EXPECT_EQ(repulsion_cutoff(params), 0.0);
}

TEST(NeighbourGrid, QueryIsCompleteAndSorted) {
  std::mt19937 rng(21);
  const auto bodies = random_swarm(2000, 500, rng);
  std::vector<Eigen::Vector3d> positions;
  for (const auto& b : bodies) positions.push_back(b.p);
  NeighbourGrid grid(27.0);
  grid.rebuild(positions);
  std::vector<int> out;
  for (std::size_t i = 0; i < bodies.size(); i += 7) {
    grid.query(positions[i], 27.0, out);
    EXPECT_TRUE(std::is_sorted(out.begin(), out.end()));
    for (std::size_t j = 0; j < bodies.size(); ++j) {
      if ((positions[i] - positions[j]).head<2>().norm() < 27.0) {
        EXPECT_TRUE(std::binary_search(out.begin(), out.end(), static_cast<int>(j)));
      }
    }
  }
  // A query far outside the swarm still works (edge cells) and finds nothing in range.
  grid.query(Eigen::Vector3d(1e6, 1e6, 20), 27.0, out);
  for (int j : out) EXPECT_GT((positions[static_cast<std::size_t>(j)] - Eigen::Vector3d(1e6, 1e6, 20)).norm(), 27.0);
}

TEST(NeighbourGrid, SparseSwarmDoesNotAllocateHugeGrid) {
  std::vector<Eigen::Vector3d> positions{{0, 0, 0}, {1e7, 1e7, 0}};
  NeighbourGrid grid(1.0);
  grid.rebuild(positions);
  EXPECT_GT(grid.cell_size(), 1e5);
  std::vector<int> out;
  grid.query(positions[0], 1.0, out);
  EXPECT_TRUE(std::find(out.begin(), out.end(), 0) != out.end());
}

}  // namespace
}  // namespace swarm

#include "common/footprint_output.hpp"
#include "common/neighbour_candidates.hpp"

namespace swarm {
namespace {

TEST(NeighbourCandidates, NeverMissesANeighbourAndIsSymmetric) {
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> xy(-40, 40), z(2, 60), ang(-3.14, 3.14);
  const SensorGeometry g = SensorGeometry::from_phi_deg(40);  // long look-ahead: L ~ 1.2 rz
  const double cutoff = 27.0;
  int neighbours = 0, far = 0, far_kept = 0, excluded = 0;
  for (int n = 0; n < 20000; ++n) {
    StateVector a, b;
    a << xy(rng), xy(rng), ang(rng), 0, 0, z(rng), 0;
    b << xy(rng), xy(rng), ang(rng), 0, 0, z(rng), 0;
    const Eigen::Vector3d ga = footprint_output(a, g), gb = footprint_output(b, g);
    const bool cand = may_be_neighbours(ga, gb, g.c, cutoff);
    EXPECT_EQ(cand, may_be_neighbours(gb, ga, g.c, cutoff));
    if ((body_position(a) - body_position(b)).norm() < cutoff) {
      ++neighbours;
      EXPECT_TRUE(cand);
    }
    // The header's bound: footprints further apart than cutoff + L_a + L_b (beyond the
    // 1e-9 relative rounding margin) cannot hold neighbours and must be excluded.
    const double reach = cutoff + g.c * ga.z() + g.c * gb.z();
    if ((ga - gb).norm() > reach * (1 + 1e-6)) {
      ++far;
      far_kept += cand;
    }
    excluded += !cand;
  }
  EXPECT_GT(neighbours, 100);
  // Far pairs are common in this sample, so "it does exclude far pairs" is a real test: a
  // filter that excluded only a handful would fail.
  EXPECT_GT(far, 2000);
  EXPECT_EQ(far_kept, 0) << "of " << far << " pairs beyond cutoff + L_a + L_b";
  EXPECT_GE(excluded, far);
  EXPECT_FALSE(may_be_neighbours({0, 0, 20}, {0, 0, 20}, 0.1, 0.0));
}

}  // namespace
}  // namespace swarm
