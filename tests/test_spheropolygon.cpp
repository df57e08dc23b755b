// Spheropolygon geometry (Alonso-Marroquin, EPL 83 (2008) 14001): the core whose dilated area is
// the particle's A, and the contact manifold between two dilated cores.
//
// The dilated area is checked against Green's theorem on the exact boundary (offset edges and
// corner arcs); the manifold against a brute-force closest-point search (every vertex against
// every edge, both ways) and against the closed forms of aligned squares, a wall and discs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sipdem/geometry/polygon.hpp"
#include "sipdem/geometry/spheropolygon.hpp"

#include "paper_grain.hpp"

namespace sipdem {
namespace {

constexpr double pi = std::numbers::pi;
using grain::kArea;
constexpr double kRounding = grain::kDs / 2.0;  // the default rounding d_s / 2

// Body-frame points in the world frame of a body at pose (at, angle).
std::vector<Vec2> in_world_frame(const std::vector<Vec2>& body, double angle, Vec2 at) {
  std::vector<Vec2> w;
  for (const Vec2& v : body) w.push_back(at + rotate(v, angle));
  return w;
}

Manifold collide(const std::vector<Vec2>& a, double ra, const std::vector<Vec2>& b, double rb) {
  return collide_spheropolygons(a.data(), static_cast<int>(a.size()), ra, b.data(), static_cast<int>(b.size()), rb);
}

// A core as place_cores puts it in the world: the body's vertices and edge normals turned by
// `angle`, the vertices moved to `at`, and the body's inradius.
struct Placed {
  std::vector<Vec2> vertex, normal;
  double inradius;
};
Placed placed_core(const std::vector<Vec2>& body, double angle, Vec2 at) {
  const std::vector<Vec2> normal = core_edge_normals(body);
  return {in_world_frame(body, angle, at), in_world_frame(normal, angle, {0.0, 0.0}), core_inradius(body, normal)};
}

// The engine's path.
Manifold collide(const Placed& a, double ra, const Placed& b, double rb) {
  return collide_spheropolygons(
      PlacedCore{a.vertex.data(), a.normal.data(), static_cast<int>(a.vertex.size()), ra, a.inradius,
                 vertex_mean(a.vertex.data(), static_cast<int>(a.vertex.size()))},
      PlacedCore{b.vertex.data(), b.normal.data(), static_cast<int>(b.vertex.size()), rb, b.inradius,
                 vertex_mean(b.vertex.data(), static_cast<int>(b.vertex.size()))});
}

double deepest_overlap(const Manifold& m) {
  double d = 0.0;
  for (int k = 0; k < m.count; ++k) d = std::max(d, m.points[k].overlap);
  return d;
}

// --- the core of a shape ----------------------------------------------------------------

// Area of a convex core dilated by r from Green's theorem, A = 1/2 closed integral of
// (x dy - y dx), over its boundary: each edge offset by r along its outward normal, and at
// each vertex c the arc of radius r between the neighbouring edges' normals, whose integral is
// r cx (sin phi1 - sin phi0) - r cy (cos phi1 - cos phi0) + r^2 (phi1 - phi0).
double green_dilated_area(const std::vector<Vec2>& v, double r) {
  const size_t n = v.size();
  auto normal = [&](size_t k) {
    const Vec2 e = v[(k + 1) % n] - v[k];
    return Vec2{e.y, -e.x} * (1.0 / norm(e));
  };
  double twice = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const Vec2 nk = normal(k);
    twice += cross(v[k] + nk * r, v[(k + 1) % n] + nk * r);
    const Vec2 c = v[(k + 1) % n];
    const double phi0 = std::atan2(nk.y, nk.x);
    double phi1 = std::atan2(normal((k + 1) % n).y, normal((k + 1) % n).x);
    if (phi1 < phi0) phi1 += 2.0 * pi;
    twice += r * c.x * (std::sin(phi1) - std::sin(phi0)) - r * c.y * (std::cos(phi1) - std::cos(phi0)) +
             r * r * (phi1 - phi0);
  }
  return 0.5 * twice;
}

TEST(Spheropolygon, DilatedAreaIsTheShapeArea) {
  const double r_max = std::sqrt(kArea / pi);
  for (int sides : {3, 4, 5, 6, 7, 8, 10}) {
    const std::vector<Vec2> shape = regular_polygon_vertices(sides, kArea);
    for (double r : {kRounding, 0.5e-3, 1.0e-3, 0.999 * r_max}) {
      const Spheropolygon s = spheropolygon_of({sides, kArea}, r);
      ASSERT_EQ(s.core.size(), static_cast<size_t>(sides));
      EXPECT_EQ(s.rounding, r);
      EXPECT_LT(std::abs(dilated_area(s.core, r) - kArea), 1e-12 * kArea) << "N = " << sides << ", r = " << r;
      EXPECT_LT(std::abs(green_dilated_area(s.core, r) - kArea), 1e-12 * kArea) << "N = " << sides << ", r = " << r;
      // Similar to the shape's polygon, same orientation: every vertex scaled by one factor < 1.
      const double scale = norm(s.core[0]) / norm(shape[0]);
      EXPECT_LT(scale, 1.0);
      for (int k = 0; k < sides; ++k) {
        EXPECT_LT(norm(s.core[k] - shape[k] * scale), 1e-12 * norm(shape[0])) << "N = " << sides << ", k = " << k;
      }
      EXPECT_GT(polygon_area(s.core), 0.0);  // counter-clockwise
      EXPECT_NEAR(spheropolygon_reach(s), norm(shape[0]) * scale + r, 1e-15);
    }
  }
  const Spheropolygon circle = spheropolygon_of({0, kArea}, kRounding);
  ASSERT_EQ(circle.core.size(), 1u);
  EXPECT_EQ(circle.core[0].x, 0.0);
  EXPECT_EQ(circle.core[0].y, 0.0);
  EXPECT_LT(std::abs(circle.rounding - r_max), 1e-15 * r_max);
  EXPECT_LT(std::abs(dilated_area(circle.core, circle.rounding) - kArea), 1e-12 * kArea);
  EXPECT_EQ(spheropolygon_reach(circle), circle.rounding);
}

TEST(Spheropolygon, DilatedAreaOfPointAndSegmentCores) {
  const double r = 2e-4, length = 3e-3;
  EXPECT_LT(std::abs(dilated_area({{1e-3, 2e-3}}, r) - pi * r * r), 1e-15 * pi * r * r);
  // A stadium: rectangle 2 r x L plus two half discs.
  const std::vector<Vec2> segment = {{0.0, 0.0}, {length * 0.6, length * 0.8}};
  EXPECT_LT(std::abs(dilated_area(segment, r) - (2.0 * r * length + pi * r * r)), 1e-12 * 2.0 * r * length);
}

TEST(Spheropolygon, BadRoundingThrowsNamingTheValue) {
  const double r_max = std::sqrt(kArea / pi);
  for (double r : {0.0, -1e-4, std::nan(""), 1.01 * r_max, 1.0, std::numeric_limits<double>::infinity()}) {
    try {
      (void)spheropolygon_of({6, kArea}, r);
      ADD_FAILURE() << "rounding " << r << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("rounding"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW((void)spheropolygon_of({2, kArea}, kRounding), std::invalid_argument);
  EXPECT_THROW((void)spheropolygon_of({65, kArea}, kRounding), std::invalid_argument);
  EXPECT_THROW((void)spheropolygon_of({6, 0.0}, kRounding), std::invalid_argument);
  EXPECT_NO_THROW((void)spheropolygon_of({0, kArea}, 0.0));  // a circle ignores the rounding
}

// --- the manifold against brute force ------------------------------------------------------

struct ClosestPair {
  double distance = INFINITY;
  Vec2 on_a, on_b;
};

// Closest point of segment [p, q] (a point when p == q) to x by the clamped projection.
Vec2 nearest_on(Vec2 x, Vec2 p, Vec2 q) {
  const Vec2 e = q - p;
  const double ee = dot(e, e);
  const double t = ee > 0.0 ? std::clamp(dot(x - p, e) / ee, 0.0, 1.0) : 0.0;
  return p + e * t;
}

// Exact distance between disjoint convex cores: the least of every vertex-to-edge distance,
// both ways (a point core's "edge" is its vertex, a segment's its one segment).
ClosestPair brute_closest(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  ClosestPair best;
  auto sweep = [&](const std::vector<Vec2>& from, const std::vector<Vec2>& to, bool from_is_a) {
    const size_t edges = to.size() < 3 ? 1 : to.size();
    for (const Vec2& x : from) {
      for (size_t k = 0; k < edges; ++k) {
        const Vec2 y = nearest_on(x, to[k], to[(k + 1) % to.size()]);
        const double d = norm(x - y);
        if (d < best.distance) best = from_is_a ? ClosestPair{d, x, y} : ClosestPair{d, y, x};
      }
    }
  };
  sweep(a, b, true);
  sweep(b, a, false);
  return best;
}

// A random core: a point, a segment, or a regular polygon of 3..12 or 64 sides, about its centre.
std::vector<Vec2> random_core(std::mt19937_64& rng) {
  const int kinds[] = {1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 64};
  const int n = kinds[std::uniform_int_distribution<int>(0, 10)(rng)];
  const double size = std::uniform_real_distribution<double>(0.3e-3, 1.5e-3)(rng);
  if (n == 1) return {{0.0, 0.0}};
  if (n == 2) return {{-size, 0.0}, {size, 0.0}};
  std::vector<Vec2> v = regular_polygon_vertices(n, 1.0);
  const double scale = size / norm(v[0]);
  for (Vec2& p : v) p = p * scale;
  return v;
}

double support(const std::vector<Vec2>& v, Vec2 u) {
  double h = -INFINITY;
  for (const Vec2& p : v) h = std::max(h, dot(p, u));
  return h;
}

double core_size(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double s = 0.0;
  for (const Vec2& p : a) s = std::max(s, norm(p - a[0]));
  for (const Vec2& p : b) s = std::max(s, norm(p - a[0]));
  return s;
}

TEST(SpheropolygonManifold, DeepestPointMatchesBruteForceClosestPair) {
  std::mt19937_64 rng(20240623);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int touching = 0, vertex_vertex = 0, two_point = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const std::vector<Vec2> body_a = random_core(rng), body_b = random_core(rng);
    const double ra = 0.05e-3 + 0.45e-3 * unit(rng);
    const double rb = (body_b.size() == 2 && unit(rng) < 0.3) ? 0.0 : 0.05e-3 + 0.45e-3 * unit(rng);  // some walls
    const double r = ra + rb;
    const Vec2 centre_a{0.1 * (unit(rng) - 0.5), 0.1 * (unit(rng) - 0.5)};
    const Placed pa = placed_core(body_a, 2.0 * pi * unit(rng), centre_a);
    const std::vector<Vec2>& a = pa.vertex;
    // B beyond A along u, the cores cleared by a gap g > 0 across the line normal to u.
    const double phi = 2.0 * pi * unit(rng);
    const Vec2 u{std::cos(phi), std::sin(phi)};
    Placed pb = placed_core(body_b, 2.0 * pi * unit(rng), {0.0, 0.0});
    const std::vector<Vec2> b_body = pb.vertex;
    const double gap = r * (1e-3 + 1.3 * unit(rng));
    const Vec2 centre_b = centre_a + u * (support(a, u) - dot(centre_a, u) + support(b_body, -u) + gap);
    pb.vertex = in_world_frame(b_body, 0.0, centre_b);
    const std::vector<Vec2>& b = pb.vertex;

    const ClosestPair exact = brute_closest(a, b);
    ASSERT_GT(exact.distance, 0.0);
    const Manifold m = collide(pa, ra, pb, rb);
    const std::string what = "trial " + std::to_string(trial) + ": " + std::to_string(a.size()) + " vs " +
                             std::to_string(b.size()) + " vertices";
    ASSERT_LE(m.count, 2) << what;
    if (std::abs(exact.distance - r) > 1e-12 * r) {
      EXPECT_EQ(m.count > 0, exact.distance < r) << what;
    }
    if (m.count == 0) continue;
    ++touching;
    two_point += m.count == 2;
    EXPECT_LT(std::abs(deepest_overlap(m) - (r - exact.distance)), 1e-12 * r) << what;
    EXPECT_LT(std::abs(norm(m.normal) - 1.0), 1e-14) << what;
    // The normal is the closest-pair direction, from B to A (an edge normal in a face pair).
    const Vec2 along = (exact.on_a - exact.on_b) * (1.0 / exact.distance);
    EXPECT_GT(dot(m.normal, along), 1.0 - 1e-9) << what;
    const bool vv = (m.points[0].feature & kVertexVertexFeatureBit) != 0;
    vertex_vertex += vv;
    if (vv) {
      EXPECT_EQ(m.count, 1) << what;
    }
    // The deepest point is the middle of the overlap at the closest pair.
    const Vec2 middle = (exact.on_a - along * ra + exact.on_b + along * rb) * 0.5;
    const double scale = core_size(a, b);
    const int deepest = (m.count == 2 && m.points[1].overlap > m.points[0].overlap) ? 1 : 0;
    EXPECT_LT(norm(m.points[deepest].point - middle), 1e-12 * scale) << what;
    for (int k = 0; k < m.count; ++k) EXPECT_GT(m.points[k].overlap, 0.0) << what;
    if (m.count == 2) {
      EXPECT_NE(m.points[0].feature, m.points[1].feature) << what;
    }

    // A and B swapped: the opposite normal, the same points.
    const Manifold s = collide(pb, rb, pa, ra);
    ASSERT_EQ(s.count, m.count) << what;
    EXPECT_LT(norm(s.normal + m.normal), 1e-12) << what;
    for (int k = 0; k < m.count; ++k) {
      double nearest = INFINITY, overlap = 0.0;
      for (int j = 0; j < s.count; ++j) {
        const double d = norm(s.points[j].point - m.points[k].point);
        if (d < nearest) nearest = d, overlap = s.points[j].overlap;
      }
      EXPECT_LT(nearest, 1e-12 * scale) << what;
      EXPECT_LT(std::abs(overlap - m.points[k].overlap), 1e-12 * r) << what;
    }

    // B moved by a tiny step: the same features touch. Skipped where a point is within the
    // step of leaving (overlap near 0) or the closest pair is within it of changing type.
    const Vec2 step{0.7e-9, -0.4e-9};
    const Manifold t = collide(pa, ra, {in_world_frame(b, 0.0, step), pb.normal, pb.inradius}, rb);
    bool marginal = false;
    for (int k = 0; k < m.count; ++k) marginal |= m.points[k].overlap < 1e-4 * r;
    if (!marginal && t.count == m.count) {
      for (int k = 0; k < m.count; ++k) EXPECT_EQ(t.points[k].feature, m.points[k].feature) << what;
    } else if (!marginal) {
      ADD_FAILURE() << what << ": a tiny step changed the count from " << m.count << " to " << t.count;
    }
  }
  // The sample covers every kind of contact.
  EXPECT_GT(touching, 5000);
  EXPECT_GT(vertex_vertex, 500);
  EXPECT_GT(two_point, 500);
}

// --- the pair cache -----------------------------------------------------------------------

// A core of the shapes the engine collides: a disc's point, a regular polygon of 3..10 sides, a
// rectangle, or a segment (a wall), about its centre.
std::vector<Vec2> cached_pair_core(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int kind = std::uniform_int_distribution<int>(0, 10)(rng);  // 0 point, 1 segment, 2 rectangle, else n = kind
  const double size = 0.3e-3 + 1.2e-3 * unit(rng);
  if (kind == 0) return {{0.0, 0.0}};
  if (kind == 1) return {{-size, 0.0}, {size, 0.0}};
  if (kind == 2) {
    const double h = size * (0.2 + 0.8 * unit(rng));
    return {{-size, -h}, {size, -h}, {size, h}, {-size, h}};
  }
  std::vector<Vec2> v = regular_polygon_vertices(kind, 1.0);
  const double scale = size / norm(v[0]);
  for (Vec2& q : v) q = q * scale;
  return v;
}

// The cache a pair carries from step to step (its separating axis and facing edges) changes no
// result: along random paths of small moves, touching, parting and interpenetrating, the
// manifold with the cache is the one found without it.
TEST(SpheropolygonManifold, PairCacheChangesNoResult) {
  std::mt19937_64 rng(20261220);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int touching = 0, apart = 0;
  for (int path = 0; path < 3000; ++path) {
    const std::vector<Vec2> body_a = cached_pair_core(rng), body_b = cached_pair_core(rng);
    const double ra = 0.05e-3 + 0.45e-3 * unit(rng);
    const double rb = body_b.size() == 2 ? 0.0 : 0.05e-3 + 0.45e-3 * unit(rng);
    const double r = ra + rb;
    const Vec2 centre_a{0.1 * (unit(rng) - 0.5), 0.1 * (unit(rng) - 0.5)};
    const double angle_a = 2.0 * pi * unit(rng);
    // B beyond A along u, the cores apart by a gap from -0.3 r (interpenetrating) to 1.5 r.
    const double phi = 2.0 * pi * unit(rng);
    const Vec2 u{std::cos(phi), std::sin(phi)};
    double angle_b = 2.0 * pi * unit(rng);
    const std::vector<Vec2> a_world = in_world_frame(body_a, angle_a, centre_a);
    const std::vector<Vec2> b_body = in_world_frame(body_b, angle_b, {0.0, 0.0});
    Vec2 centre_b = centre_a + u * (support(a_world, u) - dot(centre_a, u) + support(b_body, -u) + r * (1.8 * unit(rng) - 0.3));
    const Placed pa = placed_core(body_a, angle_a, centre_a);
    const PlacedCore core_a{pa.vertex.data(), pa.normal.data(), static_cast<int>(pa.vertex.size()), ra, pa.inradius,
                            vertex_mean(pa.vertex.data(), static_cast<int>(pa.vertex.size()))};
    int32_t cache = -1;
    for (int step = 0; step < 40; ++step) {
      const Placed pb = placed_core(body_b, angle_b, centre_b);
      const PlacedCore core_b{pb.vertex.data(), pb.normal.data(), static_cast<int>(pb.vertex.size()), rb, pb.inradius,
                              vertex_mean(pb.vertex.data(), static_cast<int>(pb.vertex.size()))};
      const Manifold plain = collide_spheropolygons(core_a, core_b);
      const Manifold cached = collide_spheropolygons(core_a, core_b, cache);
      const std::string what = "path " + std::to_string(path) + " step " + std::to_string(step) + ": " +
                               std::to_string(body_a.size()) + " vs " + std::to_string(body_b.size()) + " vertices";
      ASSERT_EQ(cached.count, plain.count) << what;
      (plain.count > 0 ? touching : apart) += 1;
      if (plain.count > 0) {
        EXPECT_LT(norm(cached.normal - plain.normal), 1e-12) << what;
      }
      for (int k = 0; k < plain.count; ++k) {
        EXPECT_EQ(cached.points[k].feature, plain.points[k].feature) << what;
        EXPECT_LT(norm(cached.points[k].point - plain.points[k].point), 1e-12 * r) << what;
        EXPECT_LT(std::abs(cached.points[k].overlap - plain.points[k].overlap), 1e-12 * r) << what;
      }
      // a small move: up to 0.1 r across, 0.05 rad of turn
      centre_b += Vec2{unit(rng) - 0.5, unit(rng) - 0.5} * (0.2 * r);
      angle_b += 0.1 * (unit(rng) - 0.5);
    }
  }
  EXPECT_GT(touching, 20000);
  EXPECT_GT(apart, 20000);
}

// --- closed-form pairs ---------------------------------------------------------------------

// A square spheropolygon of the default grain: core side and half-height (apothem).
struct Square {
  Spheropolygon s = spheropolygon_of({4, kArea}, kRounding);
  double side = norm(s.core[1] - s.core[0]);
  double half = 0.5 * side;
};

TEST(SpheropolygonManifold, FaceOnFaceGivesTwoEqualContactsAtTheFaceEnds) {
  const Square q;
  const double r = q.s.rounding, depth = 0.1 * r;
  const Vec2 at{0.02, -0.01};
  for (double shift : {0.0, 0.3 * q.side, -0.45 * q.side}) {
    // A on top of B, faces parallel, overlapping by depth < 2 r along y.
    const std::vector<Vec2> b = in_world_frame(q.s.core, 0.0, at);
    const std::vector<Vec2> a = in_world_frame(q.s.core, 0.0, at + Vec2{shift, 2.0 * q.half + 2.0 * r - depth});
    const Manifold m = collide(a, r, b, r);
    ASSERT_EQ(m.count, 2) << "shift " << shift;
    EXPECT_LT(norm(m.normal - Vec2{0.0, 1.0}), 1e-15);
    // The points at the ends of the faces' common extent, midway through the overlap.
    const double lo = std::max(-q.half, shift - q.half), hi = std::min(q.half, shift + q.half);
    const double y = at.y + q.half + r - 0.5 * depth;
    std::vector<double> xs;
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT(std::abs(m.points[k].overlap - depth), 1e-12 * r) << "shift " << shift;
      EXPECT_LT(std::abs(m.points[k].point.y - y), 1e-12 * q.side) << "shift " << shift;
      xs.push_back(m.points[k].point.x - at.x);
      EXPECT_EQ(m.points[k].feature & kVertexVertexFeatureBit, 0);
    }
    std::sort(xs.begin(), xs.end());
    EXPECT_LT(std::abs(xs[0] - lo), 1e-12 * q.side) << "shift " << shift;
    EXPECT_LT(std::abs(xs[1] - hi), 1e-12 * q.side) << "shift " << shift;
    // Exactly parallel faces: A's edge stays the reference, also after a rigid move of both.
    EXPECT_EQ(m.points[0].feature & kReferenceOnBBit, 0);
    const Manifold moved =
        collide(in_world_frame(a, 0.0, {3e-9, 1e-10}), r, in_world_frame(b, 0.0, {2.9e-9, 1e-10}), r);
    ASSERT_EQ(moved.count, 2);
    for (int k = 0; k < 2; ++k) EXPECT_EQ(moved.points[k].feature, m.points[k].feature);
    // Swapped: the opposite normal.
    const Manifold s = collide(b, r, a, r);
    ASSERT_EQ(s.count, 2);
    EXPECT_LT(norm(s.normal + m.normal), 1e-15);
  }
}

TEST(SpheropolygonManifold, InterpenetratingCoresKeepTheFaceNormal) {
  // Overlap beyond 2 r (the cores themselves overlap by 0.5 r): still the two face contacts.
  const Square q;
  const double r = q.s.rounding, depth = 2.5 * r;
  const std::vector<Vec2> b = in_world_frame(q.s.core, 0.0, {0.0, 0.0});
  const std::vector<Vec2> a = in_world_frame(q.s.core, 0.0, {0.1 * q.side, 2.0 * q.half + 2.0 * r - depth});
  const Manifold m = collide(a, r, b, r);
  ASSERT_EQ(m.count, 2);
  EXPECT_LT(norm(m.normal - Vec2{0.0, 1.0}), 1e-15);
  for (int k = 0; k < 2; ++k) EXPECT_LT(std::abs(m.points[k].overlap - depth), 1e-12 * r);
}

TEST(SpheropolygonManifold, FacesOfDifferentLengthsMeetAtTheShorterFaceEnds) {
  const Square big;
  const Spheropolygon small = spheropolygon_of({4, kArea / 4.0}, kRounding);
  const double small_half = 0.5 * norm(small.core[1] - small.core[0]);
  const double r = kRounding, depth = 0.25 * r, shift = 0.2 * big.side;
  const std::vector<Vec2> b = in_world_frame(big.s.core, 0.0, {0.0, 0.0});
  const std::vector<Vec2> a = in_world_frame(small.core, 0.0, {shift, big.half + small_half + 2.0 * r - depth});
  for (bool swap : {false, true}) {
    const Manifold m = swap ? collide(b, r, a, r) : collide(a, r, b, r);
    ASSERT_EQ(m.count, 2);
    EXPECT_LT(norm(m.normal - Vec2{0.0, swap ? -1.0 : 1.0}), 1e-15);
    std::vector<double> xs = {m.points[0].point.x, m.points[1].point.x};
    std::sort(xs.begin(), xs.end());
    EXPECT_LT(std::abs(xs[0] - (shift - small_half)), 1e-12 * big.side) << "swap " << swap;
    EXPECT_LT(std::abs(xs[1] - (shift + small_half)), 1e-12 * big.side) << "swap " << swap;
    for (int k = 0; k < 2; ++k) EXPECT_LT(std::abs(m.points[k].overlap - depth), 1e-12 * r);
  }
}

TEST(SpheropolygonManifold, CornerOnFaceGivesOneContact) {
  const Square q;
  const double r = q.s.rounding, gap = 0.6 * r;  // core corner to face, below 2 r
  const double diagonal = q.half * std::sqrt(2.0);
  const std::vector<Vec2> b = in_world_frame(q.s.core, 0.0, {0.0, 0.0});
  const std::vector<Vec2> a = in_world_frame(q.s.core, pi / 4.0, {0.1 * q.side, q.half + gap + diagonal});
  const Manifold m = collide(a, r, b, r);
  ASSERT_EQ(m.count, 1);
  EXPECT_LT(norm(m.normal - Vec2{0.0, 1.0}), 1e-15);
  EXPECT_LT(std::abs(m.points[0].overlap - (2.0 * r - gap)), 1e-12 * r);
  EXPECT_LT(norm(m.points[0].point - Vec2{0.1 * q.side, q.half + 0.5 * gap}), 1e-12 * q.side);
  EXPECT_EQ(m.points[0].feature & kVertexVertexFeatureBit, 0);
  const Manifold moved = collide(in_world_frame(a, 0.0, {1e-9, -1e-10}), r, b, r);
  ASSERT_EQ(moved.count, 1);
  EXPECT_EQ(moved.points[0].feature, m.points[0].feature);
}

TEST(SpheropolygonManifold, CornerOnCornerGivesOneDiagonalContact) {
  const Square q;
  const double r = q.s.rounding, gap = 1.5 * r;  // corner to corner, below 2 r
  const std::vector<Vec2> b = in_world_frame(q.s.core, 0.0, {0.0, 0.0});
  const double c = 2.0 * q.half + gap / std::sqrt(2.0);
  const std::vector<Vec2> a = in_world_frame(q.s.core, 0.0, {c, c});
  const Manifold m = collide(a, r, b, r);
  ASSERT_EQ(m.count, 1);
  EXPECT_LT(norm(m.normal - Vec2{1.0, 1.0} * (1.0 / std::sqrt(2.0))), 1e-12);
  EXPECT_LT(std::abs(m.points[0].overlap - (2.0 * r - gap)), 1e-12 * r);
  EXPECT_LT(norm(m.points[0].point - Vec2{q.half, q.half} * 1.0 - Vec2{1.0, 1.0} * (gap / std::sqrt(8.0))),
            1e-12 * q.side);
  // B's top-right corner is vertex 2 (counter-clockwise from the bottom-left), A's bottom-left 0.
  EXPECT_EQ(m.points[0].feature, vertex_vertex_feature(0, 2));
  const Manifold moved = collide(in_world_frame(a, 0.0, {1e-9, -2e-9}), r, b, r);
  ASSERT_EQ(moved.count, 1);
  EXPECT_EQ(moved.points[0].feature, m.points[0].feature);
  // Apart by more than 2 r along the diagonal though within 2 r on each axis: no contact.
  const double far = 2.0 * q.half + 2.1 * r / std::sqrt(2.0);
  EXPECT_EQ(collide(in_world_frame(q.s.core, 0.0, {far, far}), r, b, r).count, 0);
}

// --- walls (segment cores of rounding 0) and discs -------------------------------------------

const std::vector<Vec2> kWall = {{-0.02, 0.0}, {0.02, 0.0}};

TEST(SpheropolygonManifold, HexagonOnWall) {
  const Spheropolygon h = spheropolygon_of({6, kArea}, kRounding);
  const double r = h.rounding, depth = 0.2 * r;
  const double apothem = -h.core[0].y, circumradius = norm(h.core[0]);
  for (bool wall_first : {false, true}) {
    // Face down: two contacts at the face's ends, each with the full depth.
    const std::vector<Vec2> face = in_world_frame(h.core, 0.0, {0.003, apothem + r - depth});
    Manifold m = wall_first ? collide(kWall, 0.0, face, r) : collide(face, r, kWall, 0.0);
    ASSERT_EQ(m.count, 2) << "wall first " << wall_first;
    EXPECT_LT(norm(m.normal - Vec2{0.0, wall_first ? -1.0 : 1.0}), 1e-15);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT(std::abs(m.points[k].overlap - depth), 1e-12 * r);
      EXPECT_LT(std::abs(m.points[k].point.y + 0.5 * depth), 1e-12 * r);  // wall surface at 0, hexagon's at -depth
    }
    EXPECT_LT(std::abs(std::abs(m.points[0].point.x - m.points[1].point.x) - norm(h.core[1] - h.core[0])), 1e-12 * r);
    // Corner down: one.
    const std::vector<Vec2> corner = in_world_frame(h.core, pi / 6.0, {0.003, circumradius + r - depth});
    m = wall_first ? collide(kWall, 0.0, corner, r) : collide(corner, r, kWall, 0.0);
    ASSERT_EQ(m.count, 1) << "wall first " << wall_first;
    EXPECT_LT(std::abs(m.points[0].overlap - depth), 1e-12 * r);
    EXPECT_LT(norm(m.points[0].point - Vec2{0.003, -0.5 * depth}), 1e-12 * r);
  }
}

TEST(SpheropolygonManifold, DiscOnWallAndAtItsEnd) {
  const Spheropolygon d = spheropolygon_of({0, kArea}, kRounding);
  const double r = d.rounding, depth = 0.1 * r;
  const std::vector<Vec2> above = in_world_frame(d.core, 0.0, {0.01, r - depth});
  Manifold m = collide(above, r, kWall, 0.0);
  ASSERT_EQ(m.count, 1);
  EXPECT_LT(norm(m.normal - Vec2{0.0, 1.0}), 1e-15);
  EXPECT_LT(std::abs(m.points[0].overlap - depth), 1e-12 * r);
  EXPECT_LT(norm(m.points[0].point - Vec2{0.01, -0.5 * depth}), 1e-12 * r);
  // Beyond the wall's end the disc meets its end point, along the line between them.
  const Vec2 dir = Vec2{3.0, 4.0} * 0.2;
  const std::vector<Vec2> past = in_world_frame(d.core, 0.0, kWall[1] + dir * (r - depth));
  m = collide(past, r, kWall, 0.0);
  ASSERT_EQ(m.count, 1);
  EXPECT_LT(norm(m.normal - dir), 1e-12);
  EXPECT_LT(std::abs(m.points[0].overlap - depth), 1e-12 * r);
  EXPECT_EQ(m.points[0].feature, vertex_vertex_feature(0, 1));
  // Below the wall: the contact is on the other side.
  m = collide(in_world_frame(d.core, 0.0, {0.01, -(r - depth)}), r, kWall, 0.0);
  ASSERT_EQ(m.count, 1);
  EXPECT_LT(norm(m.normal - Vec2{0.0, -1.0}), 1e-15);
}

TEST(SpheropolygonManifold, DiscOnDisc) {
  const double ra = 1.4e-3, rb = 0.9e-3, d = 2.0e-3;
  const Vec2 u = Vec2{-5.0, 12.0} * (1.0 / 13.0), b_at{0.04, 0.03};
  const std::vector<Vec2> b = {b_at}, a = {b_at + u * d};
  const Manifold m = collide(a, ra, b, rb);
  ASSERT_EQ(m.count, 1);
  EXPECT_LT(norm(m.normal - u), 1e-12);
  EXPECT_LT(std::abs(m.points[0].overlap - (ra + rb - d)), 1e-12 * (ra + rb));
  // The middle of the overlap: between A's surface at d - ra and B's at rb along u from B.
  EXPECT_LT(norm(m.points[0].point - (b_at + u * (0.5 * (d - ra + rb)))), 1e-12 * d);
  EXPECT_EQ(m.points[0].feature, vertex_vertex_feature(0, 0));
  EXPECT_EQ(collide({b_at + u * (ra + rb + 1e-9)}, ra, b, rb).count, 0);
}

TEST(SpheropolygonManifold, DiscOnPolygonFaceAndCorner) {
  const Square q;
  const double r = q.s.rounding, rd = 1.0e-3, depth = 0.3 * r;
  const std::vector<Vec2> b = in_world_frame(q.s.core, 0.0, {0.0, 0.0});
  Manifold m = collide({{0.2 * q.half, q.half + r + rd - depth}}, rd, b, r);
  ASSERT_EQ(m.count, 1);
  EXPECT_LT(norm(m.normal - Vec2{0.0, 1.0}), 1e-15);
  EXPECT_LT(std::abs(m.points[0].overlap - depth), 1e-12 * r);
  EXPECT_EQ(m.points[0].feature, face_feature(true, 2, 0));  // B's top edge (vertex 2 to 3)
  const Vec2 diag = Vec2{1.0, 1.0} * (1.0 / std::sqrt(2.0));
  m = collide(b, r, {Vec2{q.half, q.half} + diag * (r + rd - depth)}, rd);
  ASSERT_EQ(m.count, 1);
  EXPECT_LT(norm(m.normal + diag), 1e-12);
  EXPECT_LT(std::abs(m.points[0].overlap - depth), 1e-12 * r);
  EXPECT_EQ(m.points[0].feature, vertex_vertex_feature(2, 0));
}

}  // namespace
}  // namespace sipdem
