// Unit tests of SearchArea (MODEL.md §5: D is the CLOSED rectangle |x - cx| <= l/2,
// |y - cy| <= w/2; l along x, w along y).

#include "allocator/search_area.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace swarm {
namespace {

// cx = 10, cy = -5, l = 8, w = 4: D = [6, 14] x [-7, -3]. All these numbers are exact in
// binary floating point, so the edges below are exactly on the boundary.
constexpr SearchArea kArea{10.0, -5.0, 8.0, 4.0};

TEST(SearchArea, CentreAndInteriorAreInside) {
  EXPECT_TRUE(kArea.contains(10.0, -5.0));
  EXPECT_TRUE(kArea.contains(7.0, -6.5));
  EXPECT_TRUE(kArea.contains(13.9, -3.1));
}

TEST(SearchArea, ClosedBoundaryEdgesAndCornersAreInside) {
  // Each edge at its midpoint: |x - cx| == l/2 or |y - cy| == w/2 exactly.
  EXPECT_TRUE(kArea.contains(14.0, -5.0));
  EXPECT_TRUE(kArea.contains(6.0, -5.0));
  EXPECT_TRUE(kArea.contains(10.0, -3.0));
  EXPECT_TRUE(kArea.contains(10.0, -7.0));
  // The four corners (both equalities at once).
  EXPECT_TRUE(kArea.contains(14.0, -3.0));
  EXPECT_TRUE(kArea.contains(14.0, -7.0));
  EXPECT_TRUE(kArea.contains(6.0, -3.0));
  EXPECT_TRUE(kArea.contains(6.0, -7.0));
}

TEST(SearchArea, OneUlpBeyondAnEdgeIsOutside) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(kArea.contains(std::nextafter(14.0, inf), -5.0));
  EXPECT_FALSE(kArea.contains(std::nextafter(6.0, -inf), -5.0));
  EXPECT_FALSE(kArea.contains(10.0, std::nextafter(-3.0, inf)));
  EXPECT_FALSE(kArea.contains(10.0, std::nextafter(-7.0, -inf)));
  EXPECT_FALSE(kArea.contains(100.0, -5.0));
  EXPECT_FALSE(kArea.contains(10.0, 100.0));
}

TEST(SearchArea, LengthIsAlongXAndWidthAlongY) {
  // l = 8 (half 4) along x, w = 4 (half 2) along y: an offset of 3 is inside along x but
  // outside along y. Swapping l and w would flip both answers.
  EXPECT_TRUE(kArea.contains(10.0 + 3.0, -5.0));
  EXPECT_FALSE(kArea.contains(10.0, -5.0 + 3.0));
}

TEST(SearchArea, MembershipIsTheLiteralAbsoluteDifferenceForm) {
  // Wherever |x - cx| <= l/2 (as MODEL.md writes it) and the bounds form cx - l/2 <= x <=
  // cx + l/2 disagree by a rounding, the literal form decides. Both axes are probed: a
  // point on the x edge (cx + l/2) with an interior y, and one on the y edge (cy + w/2) with
  // an interior x, each judged against the literal form of BOTH coordinates.
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> centre(-1000.0, 1000.0), extent(0.0, 100.0),
      fraction(-0.49, 0.49);
  auto literal = [](const SearchArea& a, double x, double y) {
    return std::abs(x - a.cx) <= a.l / 2 && std::abs(y - a.cy) <= a.w / 2;
  };
  auto bounds_x = [](const SearchArea& a, double x) {
    return a.cx - a.l / 2 <= x && x <= a.cx + a.l / 2;
  };
  auto bounds_y = [](const SearchArea& a, double y) {
    return a.cy - a.w / 2 <= y && y <= a.cy + a.w / 2;
  };
  int disagreements_x = 0, disagreements_y = 0, outside_x = 0, outside_y = 0;
  for (int k = 0; k < 10000; ++k) {
    const SearchArea a{centre(rng), centre(rng), extent(rng), extent(rng)};
    // On the x edge, y strictly inside.
    const double x_edge = a.cx + a.l / 2, y_in = a.cy + fraction(rng) * a.w;
    ASSERT_TRUE(std::abs(y_in - a.cy) < a.w / 2 || a.w == 0.0) << k;
    disagreements_x += literal(a, x_edge, y_in) != (bounds_x(a, x_edge) && bounds_y(a, y_in));
    outside_x += !literal(a, x_edge, y_in);
    ASSERT_EQ(a.contains(x_edge, y_in), literal(a, x_edge, y_in)) << k;
    // On the y edge, x strictly inside.
    const double x_in = a.cx + fraction(rng) * a.l, y_edge = a.cy + a.w / 2;
    disagreements_y += literal(a, x_in, y_edge) != (bounds_x(a, x_in) && bounds_y(a, y_edge));
    outside_y += !literal(a, x_in, y_edge);
    ASSERT_EQ(a.contains(x_in, y_edge), literal(a, x_in, y_edge)) << k;
  }
  // The two forms do differ on each axis, and some edge points fall outside on each axis,
  // so this test can tell the forms apart and would see a y test that was dropped or swapped.
  EXPECT_GT(disagreements_x, 0);
  EXPECT_GT(disagreements_y, 0);
  EXPECT_GT(outside_x, 0);
  EXPECT_GT(outside_y, 0);
}

TEST(SearchArea, ZeroExtentIsADegenerateSegment) {
  const SearchArea a{1.0, 2.0, 0.0, 6.0};  // the segment x = 1, y in [-1, 5]
  EXPECT_TRUE(a.contains(1.0, 5.0));
  EXPECT_TRUE(a.contains(1.0, -1.0));
  EXPECT_FALSE(a.contains(std::nextafter(1.0, 2.0), 2.0));
}

TEST(SearchArea, NaNIsOutside) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(kArea.contains(nan, -5.0));
  EXPECT_FALSE(kArea.contains(10.0, nan));
}

}  // namespace
}  // namespace swarm
