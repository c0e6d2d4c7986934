#pragma once
// Uniform grid over the horizontal plane for culling far neighbours, so the cost of the
// repulsion sum grows with the number of neighbours, not with N².

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace swarm {

/// Buckets points into square (x, y) cells of side >= cell_size. query() returns every
/// point whose horizontal distance to the query point may be < radius (a superset of the
/// in-range points, never missing one), as indices into the rebuild() span, in increasing
/// index order. With the span sorted by id, the result is in id order.
class NeighbourGrid {
 public:
  /// cell_size [m] > 0; typically the repulsion cut-off.
  explicit NeighbourGrid(double cell_size);

  /// Rebuilds the buckets from `positions` (only x and y are used). O(N + cells).
  void rebuild(std::span<const Eigen::Vector3d> positions);

  /// Appends to `out` (cleared first) the candidate indices within `radius` of `p`;
  /// radius must be <= the cell size used for the build.
  void query(const Eigen::Vector3d& p, double radius, std::vector<int>& out) const;

  /// As query(), but the indices come cell by cell (ascending within a cell), not sorted.
  void query_unsorted(const Eigen::Vector3d& p, double radius, std::vector<int>& out) const;

  double cell_size() const { return cell_; }

 private:
  double requested_cell_;
  double cell_ = 1.0;
  double x0_ = 0.0, y0_ = 0.0;
  std::int64_t nx_ = 0, ny_ = 0;
  std::vector<int> cell_start_;  // size nx*ny + 1, CSR offsets into sorted_
  std::vector<int> sorted_;      // point indices grouped by cell, ascending within a cell
  std::vector<int> cell_of_;     // per point
};

}  // namespace swarm
