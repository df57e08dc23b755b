#include "sipdem/geometry/convex_pieces.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sipdem {

namespace {
// A turn counts as convex only if it beats round-off of the outline's size: straight angles
// are not convex, so no piece has collinear sides.
bool strictly_left(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 u = b - a, v = c - b;
  return cross(u, v) > 1e-12 * norm(u) * norm(v);
}

// Whether p lies inside or on the triangle a, b, c (counter-clockwise).
bool in_triangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c) {
  return cross(b - a, p - a) >= 0.0 && cross(c - b, p - b) >= 0.0 && cross(a - c, p - c) >= 0.0;
}

// Triangles of the outline, each ear searched for from the ring's position `start` on.
std::vector<std::vector<int32_t>> ear_clipping(const std::vector<Vec2>& v, size_t start) {
  std::vector<int32_t> ring(v.size());
  for (size_t k = 0; k < v.size(); ++k) ring[k] = static_cast<int32_t>(k);
  std::vector<std::vector<int32_t>> triangles;
  while (ring.size() > 3) {
    const size_t m = ring.size();
    size_t ear = m;
    for (size_t e = 0; e < m && ear == m; ++e) {
      const size_t k = (start + e) % m;
      const int32_t a = ring[(k + m - 1) % m], b = ring[k], c = ring[(k + 1) % m];
      if (!strictly_left(v[a], v[b], v[c])) continue;
      bool empty = true;
      for (int32_t q : ring)
        if (q != a && q != b && q != c && in_triangle(v[q], v[a], v[b], v[c])) empty = false;
      if (empty) ear = k;
    }
    if (ear == m) throw std::invalid_argument("convex_pieces: the outline has no ear; expected a simple polygon");
    triangles.push_back({ring[(ear + m - 1) % m], ring[ear], ring[(ear + 1) % m]});
    ring.erase(ring.begin() + static_cast<long>(ear));
  }
  triangles.push_back(ring);
  return triangles;
}

bool strictly_convex(const std::vector<int32_t>& p, const std::vector<Vec2>& v) {
  const size_t m = p.size();
  for (size_t k = 0; k < m; ++k)
    if (!strictly_left(v[p[k]], v[p[(k + 1) % m]], v[p[(k + 2) % m]])) return false;
  return true;
}

// p and q joined across their shared side (p has it from a to b, q from b to a), or empty
// if they share none.
std::vector<int32_t> joined(const std::vector<int32_t>& p, const std::vector<int32_t>& q) {
  const size_t m = p.size(), l = q.size();
  for (size_t i = 0; i < m; ++i)
    for (size_t j = 0; j < l; ++j) {
      if (p[i] != q[(j + 1) % l] || p[(i + 1) % m] != q[j]) continue;
      std::vector<int32_t> out;
      for (size_t k = 0; k < m; ++k) out.push_back(p[(i + 1 + k) % m]);   // b .. a around p
      for (size_t k = 2; k < l; ++k) out.push_back(q[(j + k) % l]);       // after a around q, before b
      return out;
    }
  return {};
}

// Hertel-Mehlhorn: drops a diagonal whenever its two pieces make a strictly convex one.
std::vector<std::vector<int32_t>> merged_pieces(std::vector<std::vector<int32_t>> pieces, const std::vector<Vec2>& ccw) {
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < pieces.size() && !merged; ++i)
      for (size_t j = i + 1; j < pieces.size() && !merged; ++j) {
        std::vector<int32_t> u = joined(pieces[i], pieces[j]);
        if (u.empty() || !strictly_convex(u, ccw)) continue;
        pieces[i] = std::move(u);
        pieces.erase(pieces.begin() + static_cast<long>(j));
        merged = true;
      }
  }
  return pieces;
}
}  // namespace

ConvexPieces convex_pieces(const std::vector<Vec2>& ccw) {
  // The merge depends on the triangulation: of the ear searches from each vertex, the fewest
  // pieces (the first of equal counts).
  std::vector<std::vector<int32_t>> pieces;
  for (size_t start = 0; start < ccw.size(); ++start) {
    std::vector<std::vector<int32_t>> p = merged_pieces(ear_clipping(ccw, start), ccw);
    if (pieces.empty() || p.size() < pieces.size()) pieces = std::move(p);
  }
  ConvexPieces out;
  out.begin.push_back(0);
  for (const auto& p : pieces) {
    out.vertex.insert(out.vertex.end(), p.begin(), p.end());
    out.begin.push_back(static_cast<int32_t>(out.vertex.size()));
  }
  return out;
}

}  // namespace sipdem
