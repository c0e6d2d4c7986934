#include "allocator/search_area.hpp"

namespace swarm {

bool SearchArea::contains(double x, double y) const {
  // Bounds form of |x - cx| <= l/2: see the header for why not std::abs(x - cx). Halving is
  // exact, so the bounds are the correctly rounded edges cx ± l/2. NaN fails every comparison.
  const double hl = 0.5 * l;
  const double hw = 0.5 * w;
  return cx - hl <= x && x <= cx + hl && cy - hw <= y && y <= cy + hw;
}

}  // namespace swarm
