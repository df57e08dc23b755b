#pragma once
// Spheropolygons (Alonso-Marroquin, EPL 83 (2008) 14001; Box2D's rounded polygons): a convex
// core polygon dilated by a disc of radius `rounding`, the bump-free limit of a sub-sphere
// cover. Two touch where their cores come closer than the sum of their roundings; the
// contact manifold is found by reference-face / incident-face clipping of the closest features.
#include <cstdint>
#include <vector>

#include "sipdem/geometry/polygon.hpp"
#include "sipdem/geometry/vec2.hpp"

namespace sipdem {

// The most vertices a core may have (a ShapeDef's 64 sides).
inline constexpr int kMaxCoreVertices = 64;

// A disc is a one-vertex core (the point {0,0}). A concave core is the union of convex
// pieces (convex_pieces.hpp), each dilated by the same rounding: the Minkowski sum
// distributes over the union, so the dilated pieces make up the dilated core exactly.
struct Spheropolygon {
  std::vector<Vec2> core;    // body-frame vertices, counter-clockwise about the centroid
  std::vector<Vec2> normal;  // body-frame outward unit edge normals (core_edge_normals)
  double inradius = 0.0;     // m: core_inradius (0 for a concave core)
  double rounding = 0.0;     // m
  // A concave core's pieces (empty for a convex core, its own one piece): piece p's vertices
  // are piece_vertex[piece_begin[p]] .. piece_vertex[piece_begin[p + 1] - 1].
  std::vector<int32_t> piece_begin;     // pieces + 1
  std::vector<Vec2> piece_vertex;       // body frame, counter-clockwise within each piece
  std::vector<Vec2> piece_normal;       // outward unit normal of the piece edge from each vertex
  std::vector<int32_t> piece_core_vertex;  // the core vertex each piece vertex is
  std::vector<double> piece_inradius;   // per piece (core_inradius)
  std::vector<Vec2> piece_centre;       // per piece: its vertex mean, body frame
  std::vector<double> piece_reach;      // per piece: the farthest vertex from piece_centre plus the rounding
  std::vector<int32_t> vertex_owner;    // per core vertex: the first piece that has it

  size_t piece_count() const { return piece_begin.empty() ? 1 : piece_begin.size() - 1; }
};

// The spheropolygon of a body-frame core (counter-clockwise, a simple polygon) and rounding,
// with its edge normals, inradius and, for a concave core, its convex pieces.
Spheropolygon spheropolygon_of_core(std::vector<Vec2> core, double rounding);

// Outward unit normals of a core's edges, edge k from vertex k to k+1 (its direction turned by
// -90 degrees); a segment core's two edges face opposite ways, a point core has none.
std::vector<Vec2> core_edge_normals(const std::vector<Vec2>& core);

// The radius of a disc about the core's vertex mean that lies inside the core: the least
// distance from the mean to an edge's line, less 1e-9 of itself for the round-off of placing
// the core (0 for a point or segment core).
double core_inradius(const std::vector<Vec2>& core, const std::vector<Vec2>& normal);

// The spheropolygon of `shape` whose dilated area is exactly shape.area: a regular core similar
// to the shape's polygon (same orientation) with A_core + P_core r + pi r^2 = A, the centre
// polygon of an equal_area cover of sub-sphere radius r; an outline's core is its equal-area
// inward offset (simple_polygon.hpp: reflex corners included), cut into convex pieces when
// concave.
// A circle is the point core with rounding sqrt(A/pi) (the rounding argument is ignored).
// Throws std::invalid_argument naming the value if the rounding is not positive or so large that
// no core exists (pi r^2 >= A), or if the shape's sides or area are out of range.
Spheropolygon spheropolygon_of(const ShapeDef& shape, double rounding);

// Area of a core dilated by r: A_core + P_core r + pi r^2 (one vertex: pi r^2; two:
// 2 L r + pi r^2), less the reflex corners' overlaps for a concave one (outline_dilated_area).
double dilated_area(const std::vector<Vec2>& core, double rounding);

// Piece q (< piece_count()) of s, the whole core when it is convex, placed at X turned by the
// angle of cosine c and sine s_: its world vertices into out (kMaxCoreVertices long), returns
// their count.
int world_piece(const Spheropolygon& s, size_t q, Vec2 X, double c, double s_, Vec2* out);

// Bounding radius about the body origin: max |vertex| + rounding.
double spheropolygon_reach(const Spheropolygon& s);

// Feature keys of manifold points, non-negative int32:
//   face pair:          bit 16 = 1 when B's edge is the reference (0: A's), bits 8-15 the
//                       reference edge index (edge k runs from vertex k to k+1), bits 0-7 the
//                       incident core's vertex at that end of the clipped incident edge;
//   vertex-vertex pair: bit 17 set, bits 8-15 A's vertex index, bits 0-7 B's vertex index.
inline constexpr int32_t kVertexVertexFeatureBit = 1 << 17;
inline constexpr int32_t kReferenceOnBBit = 1 << 16;
constexpr int32_t face_feature(bool reference_on_b, int reference_edge, int incident_vertex) {
  return (reference_on_b ? kReferenceOnBBit : 0) | (reference_edge << 8) | incident_vertex;
}
constexpr int32_t vertex_vertex_feature(int vertex_a, int vertex_b) {
  return kVertexVertexFeatureBit | (vertex_a << 8) | vertex_b;
}

// One contact of a manifold.
struct ManifoldPoint {
  Vec2 point;       // world frame: the middle of the overlap along the normal, m
  double overlap;   // ra + rb - (core separation along the normal) > 0, m
  int32_t feature;  // the closest-feature pair (stable while the same features touch)
};

// normal: unit, pointing from B towards A (the force on A is along +normal). count = 0, 1 or 2.
// With count = 0, gap is a lower bound of the distance between the dilated cores (the core
// separation across an edge less the roundings; 0 where none is known).
struct Manifold {
  Vec2 normal;
  int count = 0;
  ManifoldPoint points[2];
  double gap = 0.0;  // m
};

// A dilated convex core in world coordinates: n vertices counter-clockwise, 1 <= n <=
// kMaxCoreVertices (1: a disc's point core; 2: a segment core such as a wall of rounding 0), and
// for n >= 2 the outward unit normals of its n edges (a body's, rotated with it).
struct PlacedCore {
  const Vec2* vertex;
  const Vec2* normal;
  int n;
  double rounding;  // m
  double inradius;  // m: of a disc about the vertex mean inside the core (core_inradius; 0 always does)
  Vec2 mean;        // the vertex mean (vertex_mean), m
};

// The mean of n >= 1 points.
inline Vec2 vertex_mean(const Vec2* v, int n) {
  Vec2 mean;
  for (int j = 0; j < n; ++j) mean += v[j];
  return mean * (1.0 / n);
}

// The contacts between two dilated convex cores. No heap allocation.
Manifold collide_spheropolygons(const PlacedCore& a, const PlacedCore& b);

// The same, with `axis` the pair's cache of the last step (-1: none): its separating axis,
// an edge keyed as separating_axis writes it in bits 0-16 (a pair still cleared across it by
// more than the roundings is returned at once), and the edges that faced the other core above
// (tried first in the search). On return it holds the edge of the larger separation found and
// the facing edges, or a core's vertex nearest that edge while its facing edge is not known
// (-1 for two point cores). The manifold does not depend on it.
Manifold collide_spheropolygons(const PlacedCore& a, const PlacedCore& b, int32_t& axis);

// A separating-axis key: bits 0-7 the edge, bit 16 set when it is one of B's.
constexpr int32_t separating_axis(bool on_b, int edge) { return (on_b ? kReferenceOnBBit : 0) | edge; }

// The same, the edge normals computed from the vertices.
Manifold collide_spheropolygons(const Vec2* core_a, int na, double ra, const Vec2* core_b, int nb,
                                double rb);

}  // namespace sipdem
