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
  /// Evaluated literally as MODEL.md writes it, so that every implementation of the model
  /// classifies the same floating-point footprints alike. (A point computed as `cx + l/2`
  /// can then fall outside by one rounding of x - cx; the bounds form cx - l/2 <= x would
  /// differ from the model's definition in exactly those cases.)
  /// Expects l >= 0 and w >= 0 (not checked here). l == 0 (or w == 0) is a degenerate
  /// segment: only x == cx (y == cy) is inside. Returns false if x or y is NaN.
  bool contains(double x, double y) const;
};

}  // namespace swarm
