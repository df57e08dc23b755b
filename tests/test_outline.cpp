// Shapes given by outlines (rectangles, L-shapes, crosses, irregular grains): mass
// properties against closed forms, the checks of a simple polygon, and covers of every
// side with true inward offsets (geometry/simple_polygon.hpp, decoration.hpp, cover.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <numbers>
#include <vector>

#include "paper_grain.hpp"
#include "sipdem/geometry/cover.hpp"
#include "sipdem/geometry/decoration.hpp"
#include "sipdem/geometry/polygon.hpp"
#include "sipdem/geometry/simple_polygon.hpp"

namespace sipdem {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double kArea = grain::kArea;
constexpr double kDs = grain::kDs;

double rel(double a, double b) { return std::abs(a / b - 1.0); }

// A plus sign: two bars of length l and width w crossing at their centres.
std::vector<Vec2> cross_outline(double l, double w) {
  const double a = 0.5 * l, b = 0.5 * w;
  return {{b, -a}, {b, -b}, {a, -b}, {a, b}, {b, b}, {b, a}, {-b, a}, {-b, b}, {-a, b}, {-a, -b}, {-b, -b}, {-b, -a}};
}
// An L: [0,2] x [0,1] and [0,1] x [1,3].
const std::vector<Vec2> kL = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
// An irregular digitised grain (convex and reflex corners, unequal sides, clockwise).
const std::vector<Vec2> kGrain = {{0.0, 0.0}, {-0.3, 1.1}, {0.4, 2.0}, {1.2, 1.7}, {1.0, 1.1},
                                  {1.9, 0.9}, {2.1, 0.2}, {1.3, -0.4}, {0.7, 0.3}};

// Polar moment of the rectangle [x0,x1] x [y0,y1] about the point c.
double rect_j(double x0, double x1, double y0, double y1, Vec2 c) {
  const double w = x1 - x0, h = y1 - y0, a = w * h;
  const Vec2 m{0.5 * (x0 + x1) - c.x, 0.5 * (y0 + y1) - c.y};
  return a * (w * w + h * h) / 12.0 + a * dot(m, m);
}

TEST(OutlineShape, RectangleMassPropertiesAreTheClosedForms) {
  for (const double ar : {1.0, 1.5, 3.0, 10.0}) {
    const ShapeDef s = make_rectangle_shape(ar, kArea);
    const double b = std::sqrt(kArea / ar), a = ar * b;
    const ShapeProperties p = shape_properties(s);
    EXPECT_LT(rel(polygon_area(s.outline), kArea), 1e-12) << ar;
    EXPECT_LT(norm(polygon_centroid(s.outline)), 1e-12 * a) << ar;
    EXPECT_LT(rel(p.polar_moment_per_area, (a * a + b * b) / 12.0), 1e-12) << ar;
    EXPECT_LT(rel(p.perimeter, 2.0 * (a + b)), 1e-12) << ar;
    EXPECT_LT(std::abs(s.outline[1].x - s.outline[0].x - a), 1e-12 * a) << "the long side lies along x";
  }
}

TEST(OutlineShape, LShapeAndCrossMassPropertiesAreTheClosedForms) {
  {  // L: centroid (0.75, 1.25) of two unit-area-2 bars; J by parallel axes about it.
    const ShapeDef s = make_outline_shape(kL, 4.0);
    const Vec2 c{0.75, 1.25};
    const double j = rect_j(0, 2, 0, 1, c) + rect_j(0, 1, 1, 3, c);
    EXPECT_LT(rel(shape_properties(s).polar_moment_per_area, j / 4.0), 1e-12);
    EXPECT_LT(norm(s.outline[0] - (Vec2{0, 0} - c)), 1e-12) << "centred on the centroid, not rescaled";
    // Scaled to the grain's area: J/A goes as the area.
    const ShapeDef g = make_outline_shape(kL, kArea);
    EXPECT_LT(rel(shape_properties(g).polar_moment_per_area, j / 4.0 * kArea / 4.0), 1e-12);
    EXPECT_LT(rel(polygon_area(g.outline), kArea), 1e-12);
  }
  {  // Cross of bars l x w: A = 2 l w - w^2, J = 2 J_bar - J_square (the centre counted twice).
    const double l = 3.0, w = 1.0, area = 2.0 * l * w - w * w;
    const ShapeDef s = make_outline_shape(cross_outline(l, w), area);
    const double j = 2.0 * l * w * (l * l + w * w) / 12.0 - w * w * (2.0 * w * w) / 12.0;
    EXPECT_LT(rel(shape_properties(s).polar_moment_per_area, j / area), 1e-12);
    EXPECT_LT(rel(shape_properties(s).perimeter, 4.0 * (l - w) + 4.0 * w), 1e-12);
  }
}

TEST(OutlineShape, ClockwiseInputIsTurnedCounterClockwise) {
  const ShapeDef s = make_outline_shape(kGrain, kArea);
  EXPECT_GT(polygon_area(kGrain) * -1.0, 0.0) << "the test grain is given clockwise";
  EXPECT_LT(rel(polygon_area(s.outline), kArea), 1e-12);
  EXPECT_EQ(s.sides, static_cast<int>(kGrain.size()));
}

TEST(OutlineShape, RegularPolygonByVerticesIsTheSameHostAsBySides) {
  for (const int n : {3, 4, 6, 10}) {
    SCOPED_TRACE(n);
    const ShapeDef by_sides{n, kArea};
    const ShapeDef by_vertices = make_outline_shape(regular_polygon_vertices(n, kArea), kArea);
    const HostShape a = grain::host_shape(by_sides), b = grain::host_shape(by_vertices);
    EXPECT_EQ(a.mass, b.mass);
    EXPECT_LT(rel(b.inertia, a.inertia), 1e-12);
    EXPECT_EQ(a.decoration.per_side, b.decoration.per_side);
    ASSERT_EQ(a.decoration.subspheres.size(), b.decoration.subspheres.size());
    const double R = shape_properties(by_sides).circumradius;
    for (size_t m = 0; m < a.decoration.subspheres.size(); ++m)
      EXPECT_LT(norm(a.decoration.subspheres[m].offset - b.decoration.subspheres[m].offset), 1e-12 * R) << m;
    EXPECT_LT(std::abs(a.decoration.max_reach - b.decoration.max_reach), 1e-12 * R);
    for (const Placement pl : {Placement::inset, Placement::equal_area}) {
      const Decoration da = decorate(by_sides, kDs, pl), db = decorate(by_vertices, kDs, pl);
      ASSERT_EQ(da.subspheres.size(), db.subspheres.size()) << to_string(pl);
      for (size_t m = 0; m < da.subspheres.size(); ++m)
        EXPECT_LT(norm(da.subspheres[m].offset - db.subspheres[m].offset), 1e-12 * R) << to_string(pl) << " " << m;
    }
  }
}

TEST(OutlineCheck, RefusesEveryInvalidClassAtItsVertex) {
  EXPECT_FALSE(outline_fault(kL));
  EXPECT_FALSE(outline_fault(kGrain));
  EXPECT_FALSE(outline_fault({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {0, 1}})) << "collinear vertices are allowed";
  const auto two = outline_fault({{0, 0}, {1, 0}});
  ASSERT_TRUE(two);
  EXPECT_NE(two->what.find("at least 3"), std::string::npos);
  const auto repeated = outline_fault({{0, 0}, {1, 0}, {1, 1}, {1, 0}, {0, 1}});
  ASSERT_TRUE(repeated);
  EXPECT_EQ(repeated->vertex, 3u);
  EXPECT_NE(repeated->what.find("repeats vertex 2"), std::string::npos);
  const auto flat = outline_fault({{0, 0}, {1, 1}, {2, 2}, {3, 3}});
  ASSERT_TRUE(flat);
  EXPECT_NE(flat->what.find("no area"), std::string::npos);
  const auto bowtie = outline_fault({{0, 0}, {2, 2}, {2, 0}, {0, 1}});
  ASSERT_TRUE(bowtie);
  EXPECT_EQ(bowtie->vertex, 2u) << "the side from vertex 3 crosses the side from vertex 1";
  EXPECT_NE(bowtie->what.find("crosses"), std::string::npos);
  const auto touching = outline_fault({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}});  // vertex 4 on side 1
  ASSERT_TRUE(touching);
}

TEST(OutlineCheck, OffsetFaultMarksPartsThinnerThanTwiceTheDepth) {
  const std::vector<Vec2> bar = make_rectangle_shape(10.0, 1.0).outline;  // short side 1/sqrt(10)
  const double half = 0.5 / std::sqrt(10.0);
  EXPECT_FALSE(offset_fault(bar, 0.99 * half));
  EXPECT_TRUE(offset_fault(bar, 1.01 * half));
  // A cross of arm width 1: the notch closes at depth 1/2.
  const std::vector<Vec2> plus = make_outline_shape(cross_outline(3.0, 1.0), 5.0).outline;
  EXPECT_FALSE(offset_fault(plus, 0.49));
  EXPECT_TRUE(offset_fault(plus, 0.51));
}

TEST(OutlineOffset, InwardOffsetMovesEverySideByTheDepthAtReflexCornersToo) {
  const std::vector<Vec2> v = make_outline_shape(kL, 4.0).outline;
  const double h = 0.2;
  const std::vector<Vec2> w = inward_offset(v, h);
  for (size_t k = 0; k < v.size(); ++k) {
    const Vec2 a = v[k], b = v[(k + 1) % v.size()];
    const Vec2 n = perp(b - a) * (1.0 / norm(b - a));
    EXPECT_NEAR(dot(w[k] - a, n), h, 1e-12) << k;
    EXPECT_NEAR(dot(w[(k + 1) % v.size()] - a, n), h, 1e-12) << k;
  }
  // The L's area shrinks by P h less the mitres: A - P h + h^2 sum tan(t/2) (five convex
  // right angles, one reflex).
  EXPECT_NEAR(polygon_area(w), 4.0 - 10.0 * h + h * h * (5.0 - 1.0), 1e-12);
}

// Area of the outline dilated by r on a fine grid of cell centres (inside, or within r
// of a side), the independent check of outline_dilated_area's reflex-corner term.
double grid_dilated_area(const std::vector<Vec2>& v, double r, int cells) {
  Vec2 lo = v[0], hi = v[0];
  for (Vec2 p : v) lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)}, hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  lo = lo - Vec2{r, r} * 1.01;
  hi = hi + Vec2{r, r} * 1.01;
  const double hx = (hi.x - lo.x) / cells, hy = (hi.y - lo.y) / cells;
  long in = 0;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) {
      const Vec2 p{lo.x + (i + 0.5) * hx, lo.y + (j + 0.5) * hy};
      bool inside = false, near = false;
      for (size_t k = 0, l = v.size() - 1; k < v.size(); l = k++) {
        const Vec2 a = v[l], b = v[k];
        if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) inside = !inside;
        const Vec2 e = b - a;
        const double t = std::clamp(dot(p - a, e) / dot(e, e), 0.0, 1.0);
        if (norm(a + e * t - p) <= r) near = true;
      }
      in += inside || near;
    }
  return static_cast<double>(in) * hx * hy;
}

TEST(OutlineCover, ConcaveEnvelopeAreaIsTheTrueDilation) {
  std::vector<Vec2> plus = make_outline_shape(cross_outline(3.0, 1.0), 5.0).outline;
  for (Vec2& p : plus) p = rotate(p, 0.3);  // sides off the grid's axes, so its errors average out
  const double r = 0.2;
  const double grid = grid_dilated_area(plus, r, 2000);
  const double steiner = 5.0 + polygon_perimeter(plus) * r + pi * r * r;  // the convex formula
  std::printf("  cross dilated by r = 0.2: formula %.6f, grid %.6f, convex Steiner %.6f\n",
              outline_dilated_area(plus, r), grid, steiner);
  EXPECT_LT(std::abs(outline_dilated_area(plus, r) - grid), 2e-4 * grid);
  EXPECT_GT(std::abs(steiner - grid), 5.0 * std::abs(outline_dilated_area(plus, r) - grid))
      << "four reflex corners lose 4 r^2 (1 - pi/4)";
  // The cover's envelope on the outline itself is the same dilation.
  const Decoration d = decorate(make_outline_shape(cross_outline(3.0, 1.0), 5.0), 2.0 * r, Placement::on_border);
  EXPECT_LT(rel(cover_geometry(d).envelope_area, outline_dilated_area(plus, r)), 1e-12);
}

// Area of the union of a cover's discs with the hole inside its chain filled, on a grid.
double grid_union_area(const Decoration& d, int cells) {
  std::vector<Vec2> c;
  for (const SubSphere& q : d.subspheres) c.push_back(q.offset);
  const double r = d.subspheres[0].radius;
  const double reach = d.max_reach * 1.01, h = 2.0 * reach / cells;
  long in = 0;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) {
      const Vec2 p{-reach + (i + 0.5) * h, -reach + (j + 0.5) * h};
      bool inside = false;
      for (const Vec2 q : c) inside = inside || norm(p - q) <= r;
      if (!inside)
        for (size_t k = 0, l = c.size() - 1; k < c.size(); l = k++)
          if ((c[l].y > p.y) != (c[k].y > p.y) && p.x < c[l].x + (p.y - c[l].y) * (c[k].x - c[l].x) / (c[k].y - c[l].y))
            inside = !inside;
      in += inside;
    }
  return static_cast<double>(in) * h * h;
}

TEST(OutlineCover, ConcaveUnionOfDiscsIsTheSteinerAreaLessTheScallops) {
  const Decoration d = decorate(make_outline_shape(cross_outline(3.0, 1.0), kArea), kDs, Placement::on_border);
  const double grid = grid_union_area(d, 1500), got = cover_geometry(d).union_area;
  std::printf("  cross cover: union of the discs %.6g m^2, sampled %.6g m^2 (%.2e of A)\n", got, grid,
              (got - grid) / kArea);
  EXPECT_LT(std::abs(got - grid), 2e-4 * kArea);
}

TEST(OutlineCover, SpacingAtMostDsOnEverySideOfAnIrregularGrain) {
  const ShapeDef s = make_outline_shape(kGrain, kArea);
  for (const Placement pl : {Placement::on_border, Placement::inset, Placement::equal_area}) {
    SCOPED_TRACE(to_string(pl));
    const Decoration d = decorate(s, kDs, pl);
    const auto& m = d.subspheres;
    ASSERT_GT(m.size(), s.outline.size());
    double largest = 0.0;
    for (size_t k = 0; k < m.size(); ++k) largest = std::max(largest, norm(m[(k + 1) % m.size()].offset - m[k].offset));
    EXPECT_LE(largest, kDs * (1.0 + 1e-12));
    // One sub-sphere at every corner of the centre polygon, and between corners k and k+1
    // the ceil(L_k / d_s) gaps of that side's own length.
    const std::vector<Vec2> centres = pl == Placement::on_border ? s.outline
                                      : pl == Placement::inset  ? inward_offset(s.outline, 0.5 * kDs)
                                                                : equal_area_offset(s.outline, 0.5 * kDs);
    std::vector<size_t> at;
    for (const Vec2 c : centres) {
      size_t best = 0;
      for (size_t q = 0; q < m.size(); ++q)
        if (norm(m[q].offset - c) < norm(m[best].offset - c)) best = q;
      EXPECT_LT(norm(m[best].offset - c), 1e-15);
      at.push_back(best);
    }
    std::set<size_t> gap_counts;
    for (size_t k = 0; k < centres.size(); ++k) {
      const size_t next = k + 1 == centres.size() ? m.size() : at[k + 1];
      const double side = norm(centres[(k + 1) % centres.size()] - centres[k]);
      EXPECT_EQ(next - at[k], static_cast<size_t>(std::ceil(side / kDs - 1e-12))) << "side " << k;
      gap_counts.insert(next - at[k]);
    }
    EXPECT_GT(gap_counts.size(), 1u) << "the grain's sides differ enough to need different counts";
  }
}

TEST(OutlineCover, InsetCentresLieInsideTheOutlineByHalfDs) {
  for (const auto& given : {kGrain, kL, cross_outline(3.0, 1.0)}) {
    const ShapeDef s = make_outline_shape(given, kArea);
    const Decoration d = decorate(s, kDs, Placement::inset);
    for (const SubSphere& q : d.subspheres) {
      // Inside: a point left of... a winding test, then its distance to every side >= d_s/2.
      bool inside = false;
      double nearest = 1.0;
      const auto& v = s.outline;
      for (size_t k = 0, l = v.size() - 1; k < v.size(); l = k++) {
        const Vec2 a = v[l], b = v[k], p = q.offset;
        if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) inside = !inside;
        const Vec2 e = b - a;
        const double t = std::clamp(dot(p - a, e) / dot(e, e), 0.0, 1.0);
        nearest = std::min(nearest, norm(a + e * t - p));
      }
      EXPECT_TRUE(inside);
      EXPECT_GT(nearest, 0.5 * kDs * (1.0 - 1e-9));
    }
  }
}

TEST(OutlineCover, EqualAreaEnvelopeOfAConcaveShapeIsTheArea) {
  for (const auto& given : {kL, cross_outline(3.0, 1.0), kGrain}) {
    const Decoration d = decorate(make_outline_shape(given, kArea), kDs, Placement::equal_area);
    EXPECT_LT(rel(cover_geometry(d).envelope_area, kArea), 1e-12);
  }
}

TEST(OutlineCover, LongestStraightRunSpansCollinearVertices) {
  // A 3:1 bar whose long bottom side is given as three collinear pieces, one through vertex 0.
  const double a = 3.0, b = 1.0;
  const ShapeDef split = make_outline_shape({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {0, 1}}, kArea);
  const ShapeDef through0 = make_outline_shape({{1.5, 0}, {3, 0}, {3, 1}, {0, 1}, {0, 0}}, kArea);
  const double long_side = std::sqrt(kArea * a / b);
  const auto gaps = [](double length) { return static_cast<int>(std::ceil(length / kDs - 1e-12)); };
  EXPECT_EQ(decorate(make_rectangle_shape(a / b, kArea), kDs, Placement::on_border).per_side, gaps(long_side) + 1);
  EXPECT_EQ(decorate(split, kDs, Placement::on_border).per_side, 3 * gaps(long_side / 3.0) + 1);
  EXPECT_EQ(decorate(through0, kDs, Placement::on_border).per_side, 2 * gaps(long_side / 2.0) + 1);
}

}  // namespace
}  // namespace sipdem
