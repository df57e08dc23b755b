// Convex pieces of simple polygons: every piece strictly convex and counter-clockwise, the
// pieces tile the polygon (areas summing to its area, every interior point in exactly one
// piece), and the counts a Hertel-Mehlhorn merge reaches on the usual concave grains.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sipdem/geometry/convex_pieces.hpp"
#include "sipdem/geometry/polygon.hpp"
#include "sipdem/geometry/simple_polygon.hpp"

#include "point_in_polygon.hpp"

namespace sipdem {
namespace {

std::vector<Vec2> piece_points(const ConvexPieces& c, size_t p, const std::vector<Vec2>& v) {
  std::vector<Vec2> out;
  for (int32_t k = c.begin[p]; k < c.begin[p + 1]; ++k) out.push_back(v[static_cast<size_t>(c.vertex[k])]);
  return out;
}

// Strictly inside a counter-clockwise convex polygon.
bool inside_convex(Vec2 q, const std::vector<Vec2>& p) {
  for (size_t k = 0; k < p.size(); ++k)
    if (!(cross(p[(k + 1) % p.size()] - p[k], q - p[k]) > 0.0)) return false;
  return true;
}

// Checks the pieces of `outline` and returns their count.
size_t checked_pieces(const std::vector<Vec2>& outline) {
  const ConvexPieces c = convex_pieces(outline);
  double area = 0.0;
  for (size_t p = 0; p < c.count(); ++p) {
    const std::vector<Vec2> piece = piece_points(c, p, outline);
    EXPECT_GE(piece.size(), 3u);
    EXPECT_TRUE(is_convex(piece)) << "piece " << p;
    for (double t : turning_angles(piece)) EXPECT_GT(t, 1e-9) << "piece " << p << " has a straight or reflex angle";
    EXPECT_GT(polygon_area(piece), 0.0) << "piece " << p << " is not counter-clockwise";
    area += polygon_area(piece);
  }
  const double whole = polygon_area(outline);
  EXPECT_NEAR(area, whole, 1e-12 * whole);
  // a grid of points at irrational offsets (none on a side): inside the outline, in exactly one piece
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (Vec2 q : outline) lo_x = std::min(lo_x, q.x), hi_x = std::max(hi_x, q.x), lo_y = std::min(lo_y, q.y), hi_y = std::max(hi_y, q.y);
  for (int i = 0; i < 97; ++i)
    for (int j = 0; j < 97; ++j) {
      const Vec2 q{lo_x + (hi_x - lo_x) * (i + std::numbers::sqrt2 / 3.0) / 97.0,
                   lo_y + (hi_y - lo_y) * (j + std::numbers::pi / 7.0) / 97.0};
      int in = 0;
      for (size_t p = 0; p < c.count(); ++p) in += inside_convex(q, piece_points(c, p, outline));
      EXPECT_EQ(in, inside_polygon(q, outline) ? 1 : 0) << q.x << " " << q.y;
    }
  return c.count();
}

std::vector<Vec2> cross_outline() {  // arms of width 1 reaching 3 from the centre
  return {{1, -1}, {3, -1}, {3, 1}, {1, 1}, {1, 3}, {-1, 3}, {-1, 1}, {-3, 1}, {-3, -1}, {-1, -1}, {-1, -3}, {1, -3}};
}

TEST(ConvexPieces, ConvexPolygonIsOnePiece) {
  EXPECT_EQ(checked_pieces(regular_polygon_vertices(6, 1.0)), 1u);
  EXPECT_EQ(checked_pieces(regular_polygon_vertices(64, 1.0)), 1u);
  EXPECT_EQ(checked_pieces({{0, 0}, {1, 0}, {0, 1}}), 1u);
}

// An L has one reflex corner: one diagonal from it, two pieces.
TEST(ConvexPieces, LShapeIsTwoPieces) {
  EXPECT_EQ(checked_pieces({{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}}), 2u);
}

// A cross in strictly convex pieces is its centre square and the four arms: any piece holding
// the centre and an arm has a straight angle where the arm's side meets the square's.
TEST(ConvexPieces, CrossIsCentreAndFourArms) { EXPECT_EQ(checked_pieces(cross_outline()), 5u); }

// A five-pointed star: each reflex corner parts two points; the centre pentagon takes up
// two points that share no corner (a corner's pentagon angle 108 deg plus a point's 36 deg stays
// below 180), so three points stay alone: four pieces.
TEST(ConvexPieces, StarIsFourPieces) {
  std::vector<Vec2> star;
  for (int k = 0; k < 10; ++k) {
    const double a = std::numbers::pi / 2 + k * std::numbers::pi / 5, r = k % 2 == 0 ? 1.0 : 0.382;
    star.push_back({r * std::cos(a), r * std::sin(a)});
  }
  EXPECT_EQ(checked_pieces(star), 4u);
}

// Outlines with straight angles (a comb's collinear tooth roots) and an irregular one tile too.
TEST(ConvexPieces, CombAndIrregularOutlineTile) {
  checked_pieces({{0, 0}, {7, 0}, {7, 2}, {6, 2}, {6, 1}, {5, 1}, {5, 2}, {4, 2}, {4, 1}, {3, 1}, {3, 2},
                            {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  checked_pieces({{0, 0}, {2, -0.3}, {3.1, 0.4}, {2.2, 1.0}, {3.0, 2.2}, {1.1, 1.6}, {0.2, 2.5}, {-0.6, 1.1}});
}

}  // namespace
}  // namespace sipdem
