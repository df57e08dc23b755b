#include "sipdem/geometry/spheropolygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "sipdem/geometry/convex_pieces.hpp"
#include "sipdem/geometry/decoration.hpp"
#include "sipdem/geometry/packed_vec2.hpp"
#include "sipdem/geometry/simple_polygon.hpp"

namespace sipdem {

namespace {
constexpr double pi = std::numbers::pi;

// B's edge becomes the reference only if its separation beats A's by this fraction of the
// contact's length scale (ra + rb + A's edge length), so exactly parallel faces keep A's edge
// under round-off; a reference so chosen misstates the overlap by at most that much.
constexpr double kReferenceTolerance = 1e-10;

// The separating-axis search's bounds are widened by this fraction of the pair's length scale
// (ra + rb + |mean to mean|), far above their round-off, so no edge is skipped that could win.
constexpr double kBoundSlack = 1e-12;

// The index after k around a core of n vertices (no division in the hot loops).
constexpr int next(int k, int n) { return k + 1 < n ? k + 1 : 0; }

// Writes the outward unit normals of a core's n >= 2 edges (core_edge_normals).
void edge_normals(const Vec2* v, int n, Vec2* normal) {
  for (int k = 0; k < n; ++k) {
    const Vec2 e = v[next(k, n)] - v[k];
    normal[k] = Vec2{e.y, -e.x} * (1.0 / norm(e));
  }
}

// Room for the points of a core, left uninitialised: only the first n are written, then read
// (value-initialising kMaxCoreVertices Vec2 per array would cost more than the collision).
struct CorePoints {
  CorePoints() {}
  union {
    Vec2 p[kMaxCoreVertices];
  };
};

// The separation of the other core across one edge, and the other core's vertex that has it
// (-1: not kept).
struct FaceSeparation {
  double separation = -std::numeric_limits<double>::infinity();
  int edge = -1;
  int vertex = -1;
};

// The pair cache that collide_spheropolygons keeps in `axis`: the separating axis in bits 0-16
// (separating_axis), and the edges of A and B that faced the other core, plus one, in bits
// 17-23 and 24-30 (0: not known; until a facing edge is found, the core's vertex nearest the
// separating edge stands in for it).
constexpr int32_t kFacingAShift = 17, kFacingBShift = 24;
int facing_guess(int32_t cache, int shift) { return cache < 0 ? -1 : ((cache >> shift) & 0x7f) - 1; }
int32_t pair_cache(int32_t separating, int facing_a, int facing_b) {
  return separating | ((facing_a + 1) << kFacingAShift) | ((facing_b + 1) << kFacingBShift);
}
constexpr int32_t kSeparatingAxisBits = (1 << kFacingAShift) - 1;

// A placed core's vertices relative to `origin`, each worked out where it is read. The
// collision works on PackedVec2 (packed_vec2.hpp), with the bits of its Vec2 form.
struct RelativePoints {
  const Vec2* vertex;
  PackedVec2 origin;
  PackedVec2 operator[](int k) const { return packed(vertex[k]) - origin; }
};

// The edge (of `edges` >= 2) whose outward normal most faces direction d (the first of equal
// ones), and the most that any other edge's normal goes along d.
struct Facing {
  int edge = 0;
  double runner_up = -std::numeric_limits<double>::infinity();
};
// Written without branches (the winner changes unpredictably): runner_up <= most throughout, so
// max(runner_up, min(most, along)) is the old most when along wins and max(runner_up, along) else.
//
// `guess` (the pair's facing edge of the last step, -1: none) is tried first: around a convex
// core the normals turn once, so their dot products with d rise to one peak and fall, and an edge
// beating both neighbours is the facing edge, the better neighbour the runner-up.
[[gnu::always_inline]] inline Facing facing_edge(const Vec2* normal, int edges, PackedVec2 d, int guess) {
  if (guess >= 0 && guess < edges) {
    const double along = dot(packed(normal[guess]), d);
    const double before = dot(packed(normal[guess > 0 ? guess - 1 : edges - 1]), d);
    const double after = dot(packed(normal[next(guess, edges)]), d);
    if (along > before && along > after) return {guess, std::max(before, after)};
  }
  Facing f;
  double most = dot(packed(normal[0]), d);
  for (int k = 1; k < edges; ++k) {
    const double along = dot(packed(normal[k]), d);
    f.runner_up = std::max(f.runner_up, std::min(most, along));
    f.edge = along > most ? k : f.edge;
    most = std::max(most, along);
  }
  return f;
}

// The search of max_separation past the edge facing the other core.
FaceSeparation search_separation(RelativePoints core, const Vec2* normal, int edges, RelativePoints other, int m,
                                 PackedVec2 d, double inradii, double slack, FaceSeparation facing) {
  FaceSeparation best = facing;
  for (int k = 0; k < edges; ++k) {
    const PackedVec2 n = packed(normal[k]);
    if (k == facing.edge || dot(n, d) - inradii + slack < best.separation) continue;
    const PackedVec2 base = core[k];
    double s = std::numeric_limits<double>::infinity();
    for (int j = 0; j < m && s >= best.separation; ++j) s = std::min(s, dot(n, other[j] - base));
    if (s > best.separation || (s == best.separation && k < best.edge)) best = {s, k};
  }
  return best;
}

// Separating-axis search: the edge of `core` whose line the other core's vertices clear by the
// most (the least vertex separation per edge, maximised over the edges; of equal ones the
// first), from `facing`, the separation across the edge facing the other core. The cores hold
// discs of radii summing to `inradii` about their vertex means, d apart, so the least
// separation across edge k is at most normal[k] . d - inradii: an edge whose bound, widened by
// `slack` for round-off, misses the best so far is skipped, and all others at once when the
// runner-up's does (facing_edge).
[[gnu::always_inline]] inline FaceSeparation max_separation(RelativePoints core, const Vec2* normal, int edges,
                                                            RelativePoints other, int m, PackedVec2 d, double runner_up,
                                                            double inradii, double slack, FaceSeparation facing) {
  if (runner_up - inradii + slack < facing.separation) return facing;
  return search_separation(core, normal, edges, other, m, d, inradii, slack, facing);
}

// The least separation of the other core's m vertices across edge k of a core, of normal n and
// through `base`: min over j of n . (point(j) - base), with the vertex that has it (the first of
// equal ones when every vertex is tried). Around a convex core these values fall to one trough
// and rise once, so from a vertex `start` near the trough (one of the other core's facing edge,
// the last step's or this one's) a descent finds it; with m <= 3 or no start (-1) every vertex is
// tried. A lower bound of what max_separation finds.
template <class Point>
FaceSeparation separation_across(PackedVec2 n, PackedVec2 base, int k, int m, int start, Point point) {
  const auto along = [&](int j) { return dot(n, point(j) - base); };
  if (m <= 3 || start < 0 || start >= m) {
    FaceSeparation s{std::numeric_limits<double>::infinity(), k, 0};
    for (int j = 0; j < m; ++j) {
      const double x = along(j);
      s.vertex = x < s.separation ? j : s.vertex;
      s.separation = std::min(s.separation, x);
    }
    return s;
  }
  int j = start, ahead = next(j, m);
  double at = along(j), value = along(ahead);
  if (value < at) {
    do {
      j = ahead, at = value;
      ahead = next(j, m), value = along(ahead);
    } while (value < at);
    return {at, k, j};
  }
  int behind = j > 0 ? j - 1 : m - 1;
  value = along(behind);
  while (value < at) {
    j = behind, at = value;
    behind = j > 0 ? j - 1 : m - 1, value = along(behind);
  }
  return {at, k, j};
}

// The incident edge: the one of `core` whose normal is most anti-parallel to the reference
// normal (0 for a point core, whose "edge" is its vertex; the first of equal ones).
int incident_edge(const Vec2* normal, int edges, PackedVec2 reference_normal) {
  int best = 0;
  double least = std::numeric_limits<double>::infinity();
  for (int k = 0; k < edges; ++k) {
    const double d = dot(packed(normal[k]), reference_normal);
    best = d < least ? k : best;
    least = std::min(d, least);
  }
  return best;
}

// incident_edge when the incident core's vertex nearest the reference edge is known: that
// vertex's normal cone holds the reference normal reversed, so the edge is one of the two
// that meet there.
int incident_edge_at(const Vec2* normal, int edges, PackedVec2 reference_normal, int vertex) {
  if (edges == 0) return 0;
  const int before = vertex > 0 ? vertex - 1 : edges - 1;
  const double d_before = dot(packed(normal[before]), reference_normal);
  const double d_at = dot(packed(normal[vertex]), reference_normal);
  return d_before < d_at || (d_before == d_at && before < vertex) ? before : vertex;
}

// Closest point of segment [p, q] to x: squared distance and where it lies (0 at p, 1 at q,
// -1 inside). A projection beyond an end by no more than slack (m) counts as inside, so
// faces whose ends line up exactly are not taken for vertex-vertex pairs by round-off;
// `margin` is slack times the segment's length.
struct SegmentClosest {
  double distance2;
  int end;
};
[[gnu::always_inline]] inline SegmentClosest closest_on_segment(PackedVec2 x, PackedVec2 p, PackedVec2 q,
                                                                double margin) {
  const PackedVec2 e = q - p;
  const double ee = dot(e, e);
  const double t = dot(x - p, e);
  if (t < -margin) return {dot(x - p, x - p), 0};
  if (t > ee + margin) return {dot(x - q, x - q), 1};
  const PackedVec2 d = x - (p + e * (std::clamp(t, 0.0, ee) / ee));
  return {dot(d, d), -1};
}

// Into m (of no points), one point between vertex ia of A (at va) and ib of B (at vb), normal
// along the line between them; coincident vertices (two concentric discs) take +y.
void vertex_vertex(PackedVec2 va, PackedVec2 vb, int ia, int ib, double ra, double rb, PackedVec2 origin,
                   Manifold& m) {
  const PackedVec2 d = va - vb;
  const double dist = std::sqrt(dot(d, d));
  const PackedVec2 normal = dist > 0.0 ? d * (1.0 / dist) : PackedVec2{0.0, 1.0};
  m.normal = vec2(normal);
  if (!(dist < ra + rb)) {
    m.gap = dist - (ra + rb);
    return;
  }
  m.count = 1;
  m.points[0] = {vec2(origin + (va + vb) * 0.5 + normal * (0.5 * (rb - ra))), ra + rb - dist,
                 vertex_vertex_feature(ia, ib)};
}
}  // namespace

Spheropolygon spheropolygon_of(const ShapeDef& shape, double rounding) {
  if (!(shape.area > 0.0) || !std::isfinite(shape.area))
    throw std::invalid_argument(fmt::format("spheropolygon: shape area {} m^2 is not a positive number", shape.area));
  if (shape.sides == 0) return spheropolygon_of_core({Vec2{0.0, 0.0}}, std::sqrt(shape.area / pi));
  if (shape.sides < 3 || shape.sides > kMaxCoreVertices)
    throw std::invalid_argument(
        fmt::format("spheropolygon: sides = {} is neither 0 (circle) nor 3..{}", shape.sides, kMaxCoreVertices));
  if (!(rounding > 0.0))
    throw std::invalid_argument(fmt::format("spheropolygon: rounding {} m is not positive", rounding));
  const double free_area = shape.area - pi * rounding * rounding;
  if (!(free_area > 0.0))
    throw std::invalid_argument(fmt::format(
        "spheropolygon: rounding {} m leaves no core: pi r^2 = {} m^2 is not below the shape's area {} m^2",
        rounding, pi * rounding * rounding, shape.area));
  // The core is the shape's polygon shrunk so that A_core + P_core r + pi r^2 = A: the
  // centre polygon of an equal_area cover of sub-sphere radius r (decoration.hpp).
  return spheropolygon_of_core(
      shape.outline.empty()
          ? regular_polygon_with_circumradius(shape.sides, circumradius_for_dilated_area(shape.sides, rounding, shape.area))
          : equal_area_offset(shape.outline, rounding),
      rounding);
}

Spheropolygon spheropolygon_of_core(std::vector<Vec2> core, double rounding) {
  Spheropolygon s;
  s.normal = core_edge_normals(core);
  s.rounding = rounding;
  if (core.size() < 3 || is_convex(core)) {
    s.inradius = core_inradius(core, s.normal);
    s.core = std::move(core);
    return s;
  }
  const ConvexPieces pieces = convex_pieces(core);
  s.piece_begin = pieces.begin;
  s.vertex_owner.assign(core.size(), -1);
  for (size_t p = 0; p < pieces.count(); ++p) {
    std::vector<Vec2> v;
    for (int32_t k = pieces.begin[p]; k < pieces.begin[p + 1]; ++k) {
      const int32_t c = pieces.vertex[static_cast<size_t>(k)];
      v.push_back(core[static_cast<size_t>(c)]);
      if (s.vertex_owner[static_cast<size_t>(c)] < 0) s.vertex_owner[static_cast<size_t>(c)] = static_cast<int32_t>(p);
    }
    const std::vector<Vec2> n = core_edge_normals(v);
    s.piece_vertex.insert(s.piece_vertex.end(), v.begin(), v.end());
    s.piece_normal.insert(s.piece_normal.end(), n.begin(), n.end());
    s.piece_inradius.push_back(core_inradius(v, n));
    const Vec2 centre = vertex_mean(v.data(), static_cast<int>(v.size()));
    double far = 0.0;
    for (Vec2 q : v) far = std::max(far, norm(q - centre));
    s.piece_centre.push_back(centre);
    s.piece_reach.push_back(far + rounding);
  }
  s.piece_core_vertex = pieces.vertex;
  s.core = std::move(core);
  return s;
}

std::vector<Vec2> core_edge_normals(const std::vector<Vec2>& core) {
  if (core.size() < 2) return {};
  std::vector<Vec2> normal(core.size());
  edge_normals(core.data(), static_cast<int>(core.size()), normal.data());
  return normal;
}

double core_inradius(const std::vector<Vec2>& core, const std::vector<Vec2>& normal) {
  if (core.size() < 3) return 0.0;
  const Vec2 mean = vertex_mean(core.data(), static_cast<int>(core.size()));
  double least = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < core.size(); ++k) least = std::min(least, dot(normal[k], core[k] - mean));
  return std::max(0.0, least * (1.0 - 1e-9));
}

double dilated_area(const std::vector<Vec2>& core, double rounding) {
  if (core.empty()) throw std::invalid_argument("dilated_area: the core has no vertex");
  const double disc = pi * rounding * rounding;
  if (core.size() == 1) return disc;
  if (core.size() == 2) return 2.0 * norm(core[1] - core[0]) * rounding + disc;
  return outline_dilated_area(core, rounding);
}

int world_piece(const Spheropolygon& s, size_t q, Vec2 X, double c, double s_, Vec2* out) {
  const bool whole = s.piece_begin.empty();
  const Vec2* v = whole ? s.core.data() : s.piece_vertex.data() + s.piece_begin[q];
  const int n = whole ? static_cast<int>(s.core.size()) : s.piece_begin[q + 1] - s.piece_begin[q];
  for (int k = 0; k < n; ++k) out[k] = X + rotate(v[k], c, s_);
  return n;
}

double spheropolygon_reach(const Spheropolygon& s) {
  double r = 0.0;
  for (const Vec2& v : s.core) r = std::max(r, norm(v));
  return r + s.rounding;
}

Manifold collide_spheropolygons(const Vec2* core_a, int na, double ra, const Vec2* core_b, int nb,
                                double rb) {
  CorePoints normals_a, normals_b;
  if (na > 1) edge_normals(core_a, na, normals_a.p);
  if (nb > 1) edge_normals(core_b, nb, normals_b.p);
  return collide_spheropolygons(PlacedCore{core_a, normals_a.p, na, ra, 0.0, vertex_mean(core_a, na)},
                                PlacedCore{core_b, normals_b.p, nb, rb, 0.0, vertex_mean(core_b, nb)});
}

Manifold collide_spheropolygons(const PlacedCore& core_a, const PlacedCore& core_b) {
  int32_t axis = -1;
  return collide_spheropolygons(core_a, core_b, axis);
}

Manifold collide_spheropolygons(const PlacedCore& core_a, const PlacedCore& core_b, int32_t& axis) {
  const int na = core_a.n, nb = core_b.n;
  const double ra = core_a.rounding, rb = core_b.rounding;
  const double r = ra + rb;
  // Work relative to A's first vertex, so separations carry round-off of the bodies' size,
  // not of their distance from the world origin.
  const PackedVec2 origin = packed(core_a.vertex[0]);
  const RelativePoints a{core_a.vertex, origin}, b{core_b.vertex, origin};
  // Every return below returns m, so it is built in the caller's result. A pair that the cores
  // clear across an edge by `gap` more than the roundings is m with no point and that gap.
  Manifold m;
  // The last step's separating axis first: a pair it still clears needs nothing else.
  FaceSeparation hinted;
  const bool hint_on_b = (axis & kReferenceOnBBit) != 0;
  const int guess_a = facing_guess(axis, kFacingAShift), guess_b = facing_guess(axis, kFacingBShift);
  if (axis >= 0) {
    const PlacedCore& ref = hint_on_b ? core_b : core_a;
    const RelativePoints ref_points = hint_on_b ? b : a, other_points = hint_on_b ? a : b;
    const int edge = axis & 0xff;
    if (ref.n > 1 && edge < ref.n) {
      hinted = separation_across(packed(ref.normal[edge]), ref_points[edge], edge, hint_on_b ? na : nb,
                                 hint_on_b ? guess_a : guess_b, [&](int j) { return other_points[j]; });
      if (hinted.separation > r) {
        // the other core's vertex nearest the edge stands in for its facing edge while that is not known
        if (!hint_on_b && guess_b < 0) axis = pair_cache(axis & kSeparatingAxisBits, guess_a, hinted.vertex);
        if (hint_on_b && guess_a < 0) axis = pair_cache(axis & kSeparatingAxisBits, hinted.vertex, guess_b);
        m.gap = hinted.separation - r;
        return m;
      }
    }
  }
  if (na == 1 && nb == 1) {
    axis = -1;
    vertex_vertex(a[0], b[0], 0, 0, ra, rb, origin, m);
    return m;
  }

  // Most pairs whose bounding discs overlap are cleared across the edge of one core that faces
  // the other; the search below would find a separation at least as large, so returns the same.
  const Vec2 *normal_a = core_a.normal, *normal_b = core_b.normal;
  const int edges_a = na > 1 ? na : 0, edges_b = nb > 1 ? nb : 0;
  const PackedVec2 d = packed(core_b.mean) - packed(core_a.mean);
  Facing fa, fb;
  FaceSeparation sa, sb;  // across the edges facing the other core, then the most
  if (edges_a > 0) {
    fa = facing_edge(normal_a, edges_a, d, guess_a);
    sa = !hint_on_b && hinted.edge == fa.edge
             ? hinted
             : separation_across(packed(normal_a[fa.edge]), a[fa.edge], fa.edge, nb, guess_b,
                                 [&](int j) { return b[j]; });
    if (sa.separation > r) {
      axis = pair_cache(separating_axis(false, sa.edge), fa.edge, guess_b >= 0 ? guess_b : sa.vertex);
      m.gap = sa.separation - r;
      return m;
    }
  }
  const int facing_a = edges_a > 0 ? fa.edge : -1;
  if (edges_b > 0) {
    fb = facing_edge(normal_b, edges_b, -d, guess_b);
    sb = hint_on_b && hinted.edge == fb.edge
             ? hinted
             : separation_across(packed(normal_b[fb.edge]), b[fb.edge], fb.edge, na, facing_a,
                                 [&](int j) { return a[j]; });
    if (sb.separation > r) {
      axis = pair_cache(separating_axis(true, sb.edge), facing_a, fb.edge);
      m.gap = sb.separation - r;
      return m;
    }
  }
  const int facing_b = edges_b > 0 ? fb.edge : -1;
  const double inradii = core_a.inradius + core_b.inradius;
  const double slack = kBoundSlack * (r + std::abs(d[0]) + std::abs(d[1]));
  if (edges_a > 0) sa = max_separation(a, normal_a, edges_a, b, nb, d, fa.runner_up, inradii, slack, sa);
  if (edges_b > 0) sb = max_separation(b, normal_b, edges_b, a, na, -d, fb.runner_up, inradii, slack, sb);
  axis = pair_cache(sb.separation > sa.separation ? separating_axis(true, sb.edge) : separating_axis(false, sa.edge),
                    facing_a, facing_b);
  const double separation = std::max(sa.separation, sb.separation);
  if (separation > r) {
    m.gap = separation - r;
    return m;
  }

  // An edge's direction is its outward normal turned by +90 degrees.
  const double length_a = edges_a > 0 ? dot(a[next(sa.edge, na)] - a[sa.edge], perp(packed(normal_a[sa.edge]))) : 0.0;
  const double tolerance = kReferenceTolerance * (r + length_a);
  const bool flip = sb.separation > sa.separation + tolerance;  // B's edge is the reference
  const RelativePoints ref = flip ? b : a;
  const RelativePoints inc = flip ? a : b;
  const int n_ref = flip ? nb : na, n_inc = flip ? na : nb;
  const double r_ref = flip ? rb : ra, r_inc = flip ? ra : rb;
  const FaceSeparation face = flip ? sb : sa;
  const PackedVec2 n = packed(flip ? normal_b[sb.edge] : normal_a[sa.edge]);
  const Vec2* normal_inc = flip ? normal_a : normal_b;
  const int edges_inc = flip ? edges_a : edges_b;
  const int ie = face.vertex >= 0 ? incident_edge_at(normal_inc, edges_inc, n, face.vertex)
                                  : incident_edge(normal_inc, edges_inc, n);
  const PackedVec2 t = perp(n);  // the reference edge's direction

  const int i1 = face.edge, i2 = next(face.edge, n_ref);  // reference edge v1 -> v2
  const int j1 = ie, j2 = next(ie, n_inc);                // incident edge w1 -> w2 (w1 == w2 for a point)
  const PackedVec2 v1 = ref[i1], v2 = ref[i2], w1 = inc[j1], w2 = inc[j2];
  const double length = dot(v2 - v1, t);
  const double x1 = dot(w1 - v1, t), x2 = dot(w2 - v1, t);  // the incident edge's ends along the reference edge

  // Cores apart: if the two edges are closest at an end of each, the contact is vertex-vertex.
  // Not so when the incident core's vertex of least separation lies over the reference edge:
  // its distance to the edge, that separation, is the least distance of the cores.
  const double x_nearest = face.vertex == j2 ? x2 : x1;
  const bool nearest_over_edge = face.vertex >= 0 && x_nearest >= 0.0 && x_nearest <= length;
  if (face.separation > tolerance && !nearest_over_edge) {
    struct Candidate {
      SegmentClosest c;
      int ref_vertex, inc_vertex;  // the pair's vertices when c.end >= 0
    };
    Candidate cand[4];
    int count = 0;
    const double margin_ref = tolerance * length;
    SegmentClosest c = closest_on_segment(w1, v1, v2, margin_ref);
    cand[count++] = {c, c.end == 1 ? i2 : i1, j1};
    if (n_inc > 1) {
      const double margin_inc = tolerance * dot(w2 - w1, perp(packed(normal_inc[ie])));
      c = closest_on_segment(w2, v1, v2, margin_ref);
      cand[count++] = {c, c.end == 1 ? i2 : i1, j2};
      c = closest_on_segment(v1, w1, w2, margin_inc);
      cand[count++] = {c, i1, c.end == 1 ? j2 : j1};
      c = closest_on_segment(v2, w1, w2, margin_inc);
      cand[count++] = {c, i2, c.end == 1 ? j2 : j1};
    }
    const Candidate* best = &cand[0];
    for (int k = 1; k < count; ++k) {
      const Candidate& x = cand[k];
      if (x.c.distance2 < best->c.distance2 || (x.c.distance2 == best->c.distance2 && x.c.end < 0 && best->c.end >= 0))
        best = &x;
    }
    if (best->c.end >= 0) {
      const int ia = flip ? best->inc_vertex : best->ref_vertex;
      const int ib = flip ? best->ref_vertex : best->inc_vertex;
      vertex_vertex(a[ia], b[ib], ia, ib, ra, rb, origin, m);
      return m;
    }
  }

  // Face contact: clip the incident edge to the reference edge's extent 0 <= x <= L along its
  // tangent; each end keeps its separation y along the reference normal.
  m.normal = vec2(flip ? n : -n);
  double lo = 0.0, hi = 1.0;
  if (x1 != x2) {
    const double l0 = -x1 / (x2 - x1), l1 = (length - x1) / (x2 - x1);
    lo = std::max(0.0, std::min(l0, l1));
    hi = std::min(1.0, std::max(l0, l1));
  } else if (x1 < 0.0 || x1 > length) {
    lo = 1.0, hi = 0.0;
  }
  PackedVec2 ends[2];
  int vertex[2];
  int n_ends = 0;
  if (lo > hi) {  // incident edge beyond the reference edge's ends (cores interpenetrating): its deeper end
    const bool second = dot(w2 - v1, n) < dot(w1 - v1, n);
    ends[n_ends] = second ? w2 : w1, vertex[n_ends++] = second ? j2 : j1;
  } else {
    ends[n_ends] = lo > 0.0 ? w1 + (w2 - w1) * lo : w1, vertex[n_ends++] = j1;
    if (j2 != j1 && hi > lo) ends[n_ends] = hi < 1.0 ? w1 + (w2 - w1) * hi : w2, vertex[n_ends++] = j2;
  }
  for (int k = 0; k < n_ends; ++k) {
    const double y = dot(ends[k] - v1, n);
    const double overlap = r - y;
    if (!(overlap > 0.0)) continue;
    // Midway between the reference surface (y = r_ref) and the incident one (y - r_inc).
    m.points[m.count++] = {vec2(origin + ends[k] + n * (0.5 * (r_ref - r_inc - y))), overlap,
                           face_feature(flip, i1, vertex[k])};
  }
  return m;
}

}  // namespace sipdem
