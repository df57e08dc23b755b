// Geometry validation: equal-area regular polygons (paper Fig. 1b), their mass properties
// (the host inertia I_i of eq. 6 is rho t J), the shape descriptors the study reports, and
// the sub-sphere decoration of the border dOmega (paper sec. 2.1, Fig. 1a).
//
// Every check compares an implementation against an independent closed form or against
// an independent numerical evaluation from the vertices (shoelace sums, edge lengths).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "sipdem/geometry/decoration.hpp"
#include "sipdem/geometry/polygon.hpp"

#include "paper_grain.hpp"

namespace sipdem {
namespace {

constexpr double pi = std::numbers::pi;
using grain::kArea;
using grain::kDs;
const std::vector<int> kSides = {3, 4, 5, 6, 7, 8, 9, 10, 12, 20, 64};

double rel(double got, double want) { return std::abs(got - want) / std::abs(want); }

// Outward unit normal of side k (vertices counter-clockwise: the outward normal is the
// edge direction turned by -90 degrees).
Vec2 side_normal(const std::vector<Vec2>& v, size_t k) {
  const Vec2 e = v[(k + 1) % v.size()] - v[k];
  return Vec2{e.y, -e.x} * (1.0 / norm(e));
}

double perimeter_of(const std::vector<Vec2>& v) {
  double p = 0.0;
  for (size_t k = 0; k < v.size(); ++k) p += norm(v[(k + 1) % v.size()] - v[k]);
  return p;
}

// --- polygons ------------------------------------------------------------------------

TEST(GeometryPolygon, GeneratedAreaEqualsRequestedArea) {
  // regular_polygon_vertices solves A = (N/2) R^2 sin(2 pi/N) for R; the shoelace area of
  // the vertices it returns must be the requested A (paper: all shapes of equal area).
  for (int n : kSides) {
    const std::vector<Vec2> v = regular_polygon_vertices(n, kArea);
    ASSERT_EQ(v.size(), static_cast<size_t>(n));
    EXPECT_LT(rel(polygon_area(v), kArea), 1e-12) << "N = " << n;
    // Centroid at the origin (the host's X_i), to round-off relative to the size.
    const Vec2 c = polygon_centroid(v);
    EXPECT_LT(norm(c), 1e-12 * norm(v[0])) << "N = " << n;
    // One side lies flat at the bottom, so a host at angle 0 rests on a face.
    EXPECT_NEAR(v[0].y, v[1].y, 1e-15) << "N = " << n;
    EXPECT_LT(v[0].y, 0.0);
    for (const Vec2& p : v) EXPECT_GE(p.y, v[0].y - 1e-15) << "N = " << n;
  }
}

TEST(GeometryPolygon, PolarMomentClosedFormMatchesShoelace) {
  // Closed form J/A = (R^2/6)(1 + 2 cos^2(pi/N)) (shape_properties) against the
  // shoelace-type sum over the vertices with the parallel-axis shift (polygon_polar_moment).
  for (int n : kSides) {
    const std::vector<Vec2> v = regular_polygon_vertices(n, kArea);
    const ShapeProperties p = shape_properties({n, kArea});
    EXPECT_LT(rel(p.polar_moment_per_area * kArea, polygon_polar_moment(v)), 1e-12) << "N = " << n;
  }
  // An independent fixture: the axis-aligned unit square offset from the origin, J = 1/6
  // about its centroid (b h (b^2 + h^2)/12), so the parallel-axis shift is exercised.
  const std::vector<Vec2> sq = {{2, 3}, {3, 3}, {3, 4}, {2, 4}};
  EXPECT_NEAR(polygon_polar_moment(sq), 1.0 / 6.0, 1e-14);
  EXPECT_NEAR(polygon_area(sq), 1.0, 1e-14);
  EXPECT_NEAR(polygon_centroid(sq).x, 2.5, 1e-14);
  EXPECT_NEAR(polygon_centroid(sq).y, 3.5, 1e-14);
}

TEST(GeometryPolygon, PolarMomentTendsToDiscMonotonically) {
  // At equal area the disc has the smallest polar moment, J/A = R^2/2 = A/(2 pi); a regular
  // N-gon's J/A must approach it from above, monotonically in N, and be within 1e-3
  // (relative) of it at N = 64 (the leading error is O((pi/N)^4)).
  const double disc = kArea / (2.0 * pi);
  double prev_err = INFINITY;
  for (int n : kSides) {
    const double err = shape_properties({n, kArea}).polar_moment_per_area / disc - 1.0;
    EXPECT_GT(err, 0.0) << "N = " << n;
    EXPECT_LT(err, prev_err) << "N = " << n;
    prev_err = err;
  }
  EXPECT_LT(prev_err, 1e-3);
  // The circle itself: J/A = A/(2 pi) exactly.
  EXPECT_LT(rel(shape_properties({0, kArea}).polar_moment_per_area, disc), 1e-14);
}

TEST(GeometryShape, DescriptorsMatchClosedForms) {
  for (int n : kSides) {
    const std::vector<Vec2> v = regular_polygon_vertices(n, kArea);
    const ShapeProperties p = shape_properties({n, kArea});
    const double perim = perimeter_of(v);
    const double side = norm(v[1] - v[0]);
    const double apothem = dot(v[0], side_normal(v, 0));  // distance of side 0 from the centroid
    EXPECT_EQ(p.sides, n);
    EXPECT_LT(rel(p.circumradius, norm(v[0])), 1e-12) << "N = " << n;
    EXPECT_LT(rel(p.inradius, apothem), 1e-12) << "N = " << n;
    EXPECT_LT(rel(p.side, side), 1e-12) << "N = " << n;
    EXPECT_LT(rel(p.perimeter, perim), 1e-12) << "N = " << n;
    EXPECT_LT(rel(p.equivalent_diameter, std::sqrt(4.0 * kArea / pi)), 1e-14) << "N = " << n;
    EXPECT_LT(rel(p.hydraulic_diameter, 4.0 * kArea / perim), 1e-12) << "N = " << n;
    EXPECT_LT(rel(p.roundness, 4.0 * pi * kArea / (perim * perim)), 1e-12) << "N = " << n;
    // Regular N-gon: 4 pi A / P^2 = pi / (N tan(pi/N)), independent of the area.
    EXPECT_LT(rel(p.roundness, pi / (n * std::tan(pi / n))), 1e-12) << "N = " << n;
    EXPECT_LT(p.roundness, 1.0);
  }
  // Known values: square pi/4, triangle pi/(3 sqrt 3), hexagon pi/(2 sqrt 3).
  EXPECT_NEAR(shape_properties({4, kArea}).roundness, pi / 4.0, 1e-14);
  EXPECT_NEAR(shape_properties({3, kArea}).roundness, pi / (3.0 * std::sqrt(3.0)), 1e-14);
  EXPECT_NEAR(shape_properties({6, kArea}).roundness, pi / (2.0 * std::sqrt(3.0)), 1e-14);
  // Reference numbers of the study (docs/validation.md): d_eq = 2.877 mm for A = 6.5 mm^2.
  EXPECT_NEAR(shape_properties({6, kArea}).equivalent_diameter, 2.877e-3, 0.0005e-3);

  // Circle: radius sqrt(A/pi), roundness 1, and D_h = d_eq.
  const ShapeProperties c = shape_properties({0, kArea});
  const double r = std::sqrt(kArea / pi);
  EXPECT_LT(rel(c.circumradius, r), 1e-14);
  EXPECT_LT(rel(c.inradius, r), 1e-14);
  EXPECT_LT(rel(c.perimeter, 2.0 * pi * r), 1e-14);
  EXPECT_NEAR(c.roundness, 1.0, 1e-14);
  EXPECT_LT(rel(c.hydraulic_diameter, c.equivalent_diameter), 1e-14);
  EXPECT_LT(rel(c.equivalent_diameter, 2.0 * r), 1e-14);
}

// --- sub-sphere decoration -------------------------------------------------------------

// The polygon on which the sub-sphere centres are meant to lie: the host polygon itself
// (on_border), or the polygon whose sides are moved inward by r_s (inset): vertex radius
// R - r_s / cos(pi/N).
std::vector<Vec2> centre_polygon(int n, double ds, Placement pl) {
  std::vector<Vec2> v = regular_polygon_vertices(n, kArea);
  if (pl == Placement::inset) {
    const double shrink = 0.5 * ds / std::cos(pi / n);
    for (Vec2& p : v) p = p * ((norm(p) - shrink) / norm(p));
  }
  return v;
}

void check_decoration(int n, double ds, Placement pl) {
  SCOPED_TRACE(::testing::Message() << "N = " << n << ", d_s = " << ds << ", " << to_string(pl));
  const Decoration d = decorate({n, kArea}, ds, pl);
  const std::vector<Vec2> host = regular_polygon_vertices(n, kArea);
  const std::vector<Vec2> cv = centre_polygon(n, ds, pl);
  const double R = norm(host[0]);
  const double rs = 0.5 * ds;
  const double apothem = shape_properties({n, kArea}).inradius;
  const auto& s = d.subspheres;

  // Count: (per_side - 1) per side, vertices shared between neighbouring sides; the
  // number of gaps per side is ceil(L'/d_s) (L' the side of the centre polygon).
  ASSERT_GE(d.per_side, 2);
  ASSERT_EQ(s.size(), static_cast<size_t>(n * (d.per_side - 1)));
  const double side = norm(cv[1] - cv[0]);
  EXPECT_EQ(d.per_side - 1, std::max(1, static_cast<int>(std::ceil(side / ds - 1e-9))));
  for (const SubSphere& m : s) EXPECT_EQ(m.radius, rs);

  // Spacing: consecutive centres along the border (the list runs around the polygon) are
  // never more than d_s apart, so no neighbour's sub-sphere can slip between them.
  double max_gap = 0.0;
  for (size_t k = 0; k < s.size(); ++k) max_gap = std::max(max_gap, norm(s[(k + 1) % s.size()].offset - s[k].offset));
  EXPECT_LE(max_gap, ds * (1.0 + 1e-12));

  // Every vertex carries exactly one sub-sphere.
  for (const Vec2& vtx : cv) {
    int hits = 0;
    for (const SubSphere& m : s) hits += norm(m.offset - vtx) < 1e-12 * R;
    EXPECT_EQ(hits, 1) << "vertex (" << vtx.x << ", " << vtx.y << ")";
  }

  // Every centre lies on the centre polygon: on at least one side line and inside all.
  const double centre_apothem = pl == Placement::inset ? apothem - rs : apothem;
  for (const SubSphere& m : s) {
    double support = -INFINITY;
    for (size_t k = 0; k < cv.size(); ++k) support = std::max(support, dot(m.offset, side_normal(host, k)));
    EXPECT_NEAR(support, centre_apothem, 1e-12 * apothem);
  }

  // Envelope: along each side normal, the furthest point of the sub-sphere discs,
  // max(centre . n + r_s), is the apothem for inset (the envelope is the polygon) and the
  // apothem + r_s for on_border (the discs stand out by r_s).
  for (size_t k = 0; k < host.size(); ++k) {
    double reach = -INFINITY;
    for (const SubSphere& m : s) reach = std::max(reach, dot(m.offset, side_normal(host, k)) + m.radius);
    const double want = pl == Placement::inset ? apothem : apothem + rs;
    EXPECT_LT(std::abs(reach - want), 1e-12 * apothem) << "side " << k;
  }

  // Bounding radius of the host (used by the broad phase and pour spacing).
  const double want_reach = (pl == Placement::inset ? R - rs / std::cos(pi / n) : R) + rs;
  EXPECT_LT(rel(d.max_reach, want_reach), 1e-12);
}

TEST(GeometryDecoration, SpacingVerticesAndEnvelopeBothPlacements) {
  for (Placement pl : {Placement::on_border, Placement::inset})
    for (int n : kSides) check_decoration(n, kDs, pl);
  for (int n : kSides) {
    // A side that is an exact multiple of d_s must not get an extra gap (the spacing then
    // equals d_s), and a d_s longer than the side still leaves the two vertices (spacing = L).
    const double side = shape_properties({n, kArea}).side;
    check_decoration(n, side / 4.0, Placement::on_border);
    EXPECT_EQ(decorate({n, kArea}, side / 4.0, Placement::on_border).per_side, 5) << "N = " << n;
    check_decoration(n, 1.5 * side, Placement::on_border);
    EXPECT_EQ(decorate({n, kArea}, 1.5 * side, Placement::on_border).per_side, 2) << "N = " << n;
  }
}

TEST(GeometryDecoration, DefaultSubSphereCountsOfTheStudy) {
  // The inset counts of docs/validation.md for d_s = 0.36 mm: ceil(L'/d_s) gaps per edge,
  // N_s = n ceil(L'/d_s) with L' = 2 (R - r_s/cos(pi/n)) sin(pi/n).
  const std::vector<std::pair<int, int>> want = {{3, 30}, {4, 28}, {5, 25}, {6, 24}, {7, 28}, {8, 24}, {10, 30}};
  for (auto [n, count] : want)
    EXPECT_EQ(decorate({n, kArea}, kDs, Placement::inset).subspheres.size(), static_cast<size_t>(count)) << "N = " << n;
}

TEST(GeometryDecoration, CircleIsOneDiscOfFullRadius) {
  const double r = std::sqrt(kArea / pi);
  for (Placement pl : {Placement::on_border, Placement::inset}) {
    const Decoration d = decorate({0, kArea}, kDs, pl);
    ASSERT_EQ(d.subspheres.size(), 1u);
    EXPECT_EQ(d.subspheres[0].offset.x, 0.0);
    EXPECT_EQ(d.subspheres[0].offset.y, 0.0);
    EXPECT_LT(rel(d.subspheres[0].radius, r), 1e-14);
    EXPECT_LT(rel(d.max_reach, r), 1e-14);
    EXPECT_EQ(d.per_side, 0);
  }
}

}  // namespace
}  // namespace sipdem
