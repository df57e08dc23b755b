// The sub-sphere cover as a neighbour meets it (geometry/cover.hpp) and the equal-size
// covers (placement "equal_area", ring circles): envelope and union areas against a
// sampled estimate of the discs, the equal_area envelope against A, spacing, the groove angle
// against the resting position found numerically, and the paper's decorations unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "sipdem/geometry/cover.hpp"
#include "sipdem/geometry/decoration.hpp"
#include "sipdem/geometry/polygon.hpp"

#include "paper_grain.hpp"

namespace sipdem {
namespace {

constexpr double pi = std::numbers::pi;
using grain::kArea;
using grain::kDs;
const std::vector<int> kShapes = {3, 4, 5, 6, 7, 8, 9, 10, 0};  // 0: a ring circle
const std::vector<Placement> kPlacements = {Placement::on_border, Placement::inset, Placement::equal_area};

Decoration cover_of(int sides, Placement pl, double ds = kDs) {
  return decorate({sides, kArea}, ds, pl, CircleCover::ring);
}

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double t = std::clamp(dot(p - a, e) / dot(e, e), 0.0, 1.0);
  return norm(p - (a + e * t));
}

// Areas estimated from one random point in each cell of an n x n grid over the square
// |x|, |y| < reach about the host (stratified sampling: a plain grid aliases with the
// evenly spaced scallops): the envelope (inside the centre chain, or within r of one of
// its segments) and the union of the discs (inside the chain, or within r of a centre).
// The chain is convex and counter-clockwise.
struct SampledAreas {
  double envelope = 0.0, union_ = 0.0;
};
SampledAreas sampled_areas(const Decoration& d, int n) {
  const auto& s = d.subspheres;
  const double r = s[0].radius, half = d.max_reach;
  const double h = 2.0 * half / n;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long in_env = 0, in_union = 0;
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) {
      const Vec2 p{-half + (ix + u(rng)) * h, -half + (iy + u(rng)) * h};
      bool inside = true, near_centre = false;
      double to_chain = INFINITY;
      for (size_t k = 0; k < s.size(); ++k) {
        const Vec2 a = s[k].offset, b = s[(k + 1) % s.size()].offset;
        inside = inside && cross(b - a, p - a) >= 0.0;
        near_centre = near_centre || norm(p - a) <= r;
        to_chain = std::min(to_chain, segment_distance(p, a, b));
      }
      in_env += inside || to_chain <= r;
      in_union += inside || near_centre;
    }
  return {in_env * h * h, in_union * h * h};
}

// 1200^2 cells of h ~ 3 um: about 5000 cells straddle a boundary, each off by at most
// h^2 / 2, so the standard error is about 5e-5 A; the tolerance is 4 of them. The
// scallops the union test resolves amount to 2-5 % of A.
constexpr int kCells = 1200;
constexpr double kSampleTol = 2e-4;

TEST(Cover, EnvelopeAndUnionAgainstSampledAreas) {
  for (Placement pl : kPlacements)
    for (int n : kShapes) {
      SCOPED_TRACE(::testing::Message() << "sides " << n << ", " << to_string(pl));
      const Decoration d = cover_of(n, pl);
      const CoverGeometry g = cover_geometry(d);
      const SampledAreas sampled = sampled_areas(d, kCells);
      EXPECT_NEAR(g.envelope_area / kArea, sampled.envelope / kArea, kSampleTol);
      EXPECT_NEAR(g.union_area / kArea, sampled.union_ / kArea, kSampleTol);
      std::printf("  sides %2d %-10s envelope / A %.6f sampled %.6f, union / A %.6f sampled %.6f\n", n,
                  to_string(pl).c_str(), g.envelope_area / kArea, sampled.envelope / kArea, g.union_area / kArea,
                  sampled.union_ / kArea);
      EXPECT_LT(g.union_area, g.envelope_area - 0.01 * kArea) << "the scallops are missing";
    }
}

TEST(Cover, EqualAreaEnvelopeIsTheParticleArea) {
  for (int n : kShapes)
    for (double ds : {kDs, 0.5 * kDs, 2.0 * kDs}) {
      const CoverGeometry g = cover_geometry(cover_of(n, Placement::equal_area, ds));
      EXPECT_LT(std::abs(g.envelope_area / kArea - 1.0), 1e-9) << "sides " << n << ", d_s " << ds;
      EXPECT_LT(std::abs(g.envelope_equivalent_diameter / std::sqrt(4.0 * kArea / pi) - 1.0), 1e-9);
    }
}

TEST(Cover, OnBorderAndInsetEnvelopesFollowSteiner) {
  // On the border the centre polygon is the host's (A + P r + pi r^2); inset, its sides are
  // moved in by r so the envelope is the host polygon with its corners rounded off:
  // A - (N tan(pi/N) - pi) r^2.
  const double r = 0.5 * kDs;
  for (int n : {3, 4, 5, 6, 7, 8, 9, 10}) {
    const ShapeProperties p = shape_properties({n, kArea});
    const double on_border = cover_geometry(cover_of(n, Placement::on_border)).envelope_area;
    const double inset = cover_geometry(cover_of(n, Placement::inset)).envelope_area;
    EXPECT_LT(std::abs(on_border / (kArea + p.perimeter * r + pi * r * r) - 1.0), 1e-12) << n;
    EXPECT_LT(std::abs(inset / (kArea - (n * std::tan(pi / n) - pi) * r * r) - 1.0), 1e-12) << n;
  }
  // The figures for d_s = 0.36 mm, A = 6.5 mm^2.
  const std::vector<std::pair<int, double>> excess = {{3, 0.338}, {4, 0.298}, {6, 0.278}, {10, 0.270}};
  for (auto [n, want] : excess)
    EXPECT_NEAR(cover_geometry(cover_of(n, Placement::on_border)).envelope_area / kArea - 1.0, want, 5e-4) << n;
}

TEST(Cover, SpacingNeverExceedsTheDiameter) {
  for (Placement pl : kPlacements)
    for (int n : kShapes)
      for (double ds : {kDs, 0.37 * kDs, 2.5 * kDs}) {
        const Decoration d = cover_of(n, pl, ds);
        const auto& s = d.subspheres;
        double largest = 0.0;
        for (size_t k = 0; k < s.size(); ++k) largest = std::max(largest, norm(s[(k + 1) % s.size()].offset - s[k].offset));
        EXPECT_LE(largest, ds * (1.0 + 1e-12)) << n << " " << to_string(pl);
        EXPECT_NEAR(cover_geometry(d).spacing_over_ds, largest / ds, 1e-15);
        if (n == 0) {
          // A ring takes the fewest sub-spheres that keep the spacing: one fewer would not.
          const double rc = norm(s[0].offset);
          const int count = static_cast<int>(s.size());
          EXPECT_EQ(d.per_side, 2);
          if (pl != Placement::equal_area) {
            EXPECT_GT(2.0 * rc * std::sin(pi / (count - 1)), ds) << to_string(pl);
          }
        }
      }
}

TEST(Cover, RingRadiusPerPlacement) {
  const double R = std::sqrt(kArea / pi), r = 0.5 * kDs;
  const double on_border = norm(cover_of(0, Placement::on_border).subspheres[0].offset);
  const double inset = norm(cover_of(0, Placement::inset).subspheres[0].offset);
  const double equal = norm(cover_of(0, Placement::equal_area).subspheres[0].offset);
  EXPECT_LT(std::abs(on_border / R - 1.0), 1e-14);
  EXPECT_LT(std::abs(inset / (R - r) - 1.0), 1e-14);
  // The n-gon of centres dilated by r has area A: R_c a little above the smooth ring's R - r.
  EXPECT_GT(equal, R - r);
  EXPECT_LT(equal, R - r + 0.1 * r);
}

TEST(Cover, GrooveAngleOfARestingSubSphere) {
  // Two neighbours at (-s/2, 0) and (s/2, 0); a third of the same diameter d lowered along
  // their bisector stops where it first touches them: found by bisection on its height.
  for (Placement pl : kPlacements)
    for (int n : kShapes) {
      const Decoration dec = cover_of(n, pl);
      const CoverGeometry g = cover_geometry(dec);
      const double d = kDs, s = g.spacing_over_ds * d;
      double lo = 0.0, hi = d;  // overlapping at lo, clear at hi
      for (int it = 0; it < 200; ++it) {
        const double y = 0.5 * (lo + hi);
        (std::hypot(0.5 * s, y) < d ? lo : hi) = y;
      }
      const double tilt = std::atan2(0.5 * s, hi);
      EXPECT_NEAR(g.groove_angle, tilt, 1e-12) << n << " " << to_string(pl);
      EXPECT_NEAR(g.groove_depth_over_ds, (d - hi) / d, 1e-12);
    }
  // At spacing d the groove is the 30 degree notch of three touching discs.
  Decoration three;
  for (Vec2 c : {Vec2{0.0, 0.0}, Vec2{kDs, 0.0}, Vec2{0.5 * kDs, 0.5 * std::sqrt(3.0) * kDs}})
    three.subspheres.push_back({c, 0.5 * kDs});
  EXPECT_NEAR(cover_geometry(three).groove_angle, pi / 6.0, 1e-14);
}

TEST(Cover, DiscCircleIsItsOwnEnvelope) {
  const CoverGeometry g = cover_geometry(decorate({0, kArea}, kDs, Placement::on_border));
  EXPECT_LT(std::abs(g.envelope_area / kArea - 1.0), 1e-14);
  EXPECT_EQ(g.union_area, g.envelope_area);
  EXPECT_EQ(g.per_side, 0);
  EXPECT_EQ(g.groove_angle, 0.0);
}

// The paper's decorations as built before equal_area and rings existed: on_border and
// inset polygons and the one-disc circle must come out bit for bit the same.
Decoration decorate_as_before(const ShapeDef& shape, double diameter, Placement placement) {
  Decoration d;
  if (shape.sides == 0) {
    const double r = std::sqrt(shape.area / pi);
    d.subspheres.push_back({{0.0, 0.0}, r});
    d.max_reach = r;
    return d;
  }
  std::vector<Vec2> v = regular_polygon_vertices(shape.sides, shape.area);
  if (placement == Placement::inset) {
    const double scale_to = 0.5 * diameter / std::cos(pi / shape.sides);
    for (Vec2& p : v) p = p * ((norm(p) - scale_to) / norm(p));
  }
  const double side = norm(v[1] - v[0]);
  const int gaps = std::max(1, static_cast<int>(std::ceil(side / diameter - 1e-12)));
  d.per_side = gaps + 1;
  for (size_t k = 0; k < v.size(); ++k) {
    const Vec2 a = v[k], b = v[(k + 1) % v.size()];
    for (int g = 0; g < gaps; ++g) d.subspheres.push_back({a + (b - a) * (static_cast<double>(g) / gaps), 0.5 * diameter});
  }
  for (const SubSphere& s : d.subspheres) d.max_reach = std::max(d.max_reach, norm(s.offset) + s.radius);
  return d;
}

TEST(Cover, PaperDecorationsUnchangedBitForBit) {
  for (Placement pl : {Placement::on_border, Placement::inset})
    for (int n : {0, 3, 4, 5, 6, 7, 8, 9, 10, 12, 20, 64})
      for (double ds : {kDs, 1e-4}) {
        const Decoration got = decorate({n, kArea}, ds, pl), want = decorate_as_before({n, kArea}, ds, pl);
        ASSERT_EQ(got.subspheres.size(), want.subspheres.size());
        for (size_t k = 0; k < got.subspheres.size(); ++k) {
          EXPECT_EQ(got.subspheres[k].offset.x, want.subspheres[k].offset.x);
          EXPECT_EQ(got.subspheres[k].offset.y, want.subspheres[k].offset.y);
          EXPECT_EQ(got.subspheres[k].radius, want.subspheres[k].radius);
        }
        EXPECT_EQ(got.max_reach, want.max_reach);
        EXPECT_EQ(got.per_side, want.per_side);
      }
}

}  // namespace
}  // namespace sipdem
