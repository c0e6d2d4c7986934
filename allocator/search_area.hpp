#pragma once
// Search area D of MODEL.md §5: the closed axis-aligned rectangle of length l (along x) and
// width w (along y) centred at the targets' centroid C.

namespace swarm {

struct SearchArea {
  double cx = 0.0;  ///< [m] centre x (the centroid C)
  double cy = 0.0;  ///< [m] centre y
  double l = 0.0;   ///< [m] extent along x
  double w = 0.0;   ///< [m] extent along y

  /// Closed membership: |x - cx| <= l/2 and |y - cy| <= w/2 (MODEL.md §5).
  ///
  /// Evaluated as cx - l/2 <= x <= cx + l/2 (and likewise for y): the same set in exact
  /// arithmetic, but a point computed as `cx + l/2` or `cx - l/2` in floating point is then
  /// always inside, which `std::abs(x - cx) <= l/2` does not guarantee (the subtraction can
  /// round up by one ulp; that happens for ~40 % of random centres).
  /// Expects l >= 0 and w >= 0 (not checked here). l == 0 (or w == 0) is a degenerate
  /// segment: only x == cx (y == cy) is inside. Returns false if x or y is NaN.
  bool contains(double x, double y) const;
};

}  // namespace swarm
