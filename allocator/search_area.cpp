#include "allocator/search_area.hpp"

#include <cmath>

namespace swarm {

bool SearchArea::contains(double x, double y) const {
  // MODEL.md §5 to the letter: |x - Cx| <= l/2 and |y - Cy| <= w/2. NaN fails both.
  return std::abs(x - cx) <= 0.5 * l && std::abs(y - cy) <= 0.5 * w;
}

}  // namespace swarm
