#include "sipdem/geometry/simple_polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sipdem/geometry/polygon.hpp"

namespace sipdem {

namespace {
// Orientation of c about the line a->b: the sign of cross(b - a, c - a).
int orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double o = cross(b - a, c - a);
  return (o > 0.0) - (o < 0.0);
}

bool on_segment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Whether the closed segments [a, b] and [c, d] share a point.
bool segments_meet(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) || (o3 == 0 && on_segment(c, d, a)) ||
         (o4 == 0 && on_segment(c, d, b));
}

Vec2 inward_normal(Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  return perp(e) * (1.0 / norm(e));
}
}  // namespace

std::optional<OutlineFault> outline_fault(const std::vector<Vec2>& v) {
  const size_t n = v.size();
  if (n < 3) return OutlineFault{n == 0 ? 0 : n - 1, "an outline needs at least 3 vertices, found " + std::to_string(n)};
  Vec2 lo = v[0], hi = v[0];
  for (Vec2 p : v) lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)}, hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  const double size = norm(hi - lo);
  for (size_t k = 1; k < n; ++k)
    for (size_t j = 0; j < k; ++j)
      if (!(norm(v[k] - v[j]) > 1e-9 * size))
        return OutlineFault{k, "repeats vertex " + std::to_string(j + 1) + "; expected every vertex once"};
  if (!(std::abs(polygon_area(v)) > 1e-12 * size * size))
    return OutlineFault{0, "the outline encloses no area (its vertices lie on one line)"};
  for (size_t k = 0; k < n; ++k) {
    const Vec2 a = v[k], b = v[(k + 1) % n];
    // A side folding back along its neighbour: collinear and reversed.
    const Vec2 c = v[(k + 2) % n];
    if (orientation(a, b, c) == 0 && dot(b - a, c - b) < 0.0)
      return OutlineFault{(k + 1) % n, "the outline turns back on itself here; expected a simple polygon"};
    for (size_t j = k + 2; j < n; ++j) {
      if (k == 0 && j == n - 1) continue;  // neighbours share vertex 0
      if (segments_meet(a, b, v[j], v[(j + 1) % n]))
        return OutlineFault{j, "its side to the next vertex crosses or touches the side from vertex " +
                                   std::to_string(k + 1) + "; expected a simple polygon (no crossing sides)"};
    }
  }
  return std::nullopt;
}

std::vector<Vec2> inward_offset(const std::vector<Vec2>& v, double h) {
  const size_t n = v.size();
  std::vector<Vec2> out(n);
  for (size_t k = 0; k < n; ++k) {
    const Vec2 na = inward_normal(v[(k + n - 1) % n], v[k]), nb = inward_normal(v[k], v[(k + 1) % n]);
    out[k] = v[k] + (na + nb) * (h / (1.0 + dot(na, nb)));
  }
  return out;
}

std::optional<OutlineFault> offset_fault(const std::vector<Vec2>& v, double h) {
  const std::vector<Vec2> w = inward_offset(v, h);
  const size_t n = v.size();
  for (size_t k = 0; k < n; ++k) {
    const size_t j = (k + 1) % n;
    if (!(dot(w[j] - w[k], v[j] - v[k]) > 0.0) || !std::isfinite(w[k].x) || !std::isfinite(w[k].y))
      return OutlineFault{k, "its side to the next vertex vanishes when moved inward"};
  }
  if (const auto f = outline_fault(w)) return OutlineFault{f->vertex, "the outline is too thin here"};
  return std::nullopt;
}

std::vector<Vec2> convex_hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {  // lower chain
    while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

double bounding_aspect_ratio(const std::vector<Vec2>& hull) {
  double best_area = std::numeric_limits<double>::infinity(), ratio = 1.0;
  for (size_t k = 0; k < hull.size(); ++k) {
    const Vec2 e = hull[(k + 1) % hull.size()] - hull[k];
    const Vec2 u = e * (1.0 / norm(e)), n = perp(u);
    double lo_u = std::numeric_limits<double>::infinity(), hi_u = -lo_u, lo_n = lo_u, hi_n = -lo_u;
    for (Vec2 p : hull) {
      lo_u = std::min(lo_u, dot(p, u)), hi_u = std::max(hi_u, dot(p, u));
      lo_n = std::min(lo_n, dot(p, n)), hi_n = std::max(hi_n, dot(p, n));
    }
    const double a = hi_u - lo_u, b = hi_n - lo_n;
    if (a * b < best_area) best_area = a * b, ratio = std::max(a, b) / std::min(a, b);
  }
  return ratio;
}

std::vector<double> turning_angles(const std::vector<Vec2>& v) {
  const size_t n = v.size();
  std::vector<double> t(n);
  for (size_t k = 0; k < n; ++k) {
    const Vec2 a = v[k] - v[(k + n - 1) % n], b = v[(k + 1) % n] - v[k];
    t[k] = std::atan2(cross(a, b), dot(a, b));
  }
  return t;
}

bool is_convex(const std::vector<Vec2>& v) {
  const std::vector<double> t = turning_angles(v);
  return std::all_of(t.begin(), t.end(), [](double x) { return x >= 0.0; });
}

double outline_dilated_area(const std::vector<Vec2>& v, double r) {
  double reflex = 0.0;
  for (double t : turning_angles(v))
    if (t < 0.0) reflex += 0.5 * -t - std::tan(0.5 * -t);
  return polygon_area(v) + polygon_perimeter(v) * r + std::numbers::pi * r * r + r * r * reflex;
}

std::vector<Vec2> equal_area_offset(const std::vector<Vec2>& v, double r) {
  const double area = polygon_area(v);
  double lo = 0.0, hi = r;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (outline_dilated_area(inward_offset(v, mid), r) > area ? lo : hi) = mid;
  }
  return inward_offset(v, 0.5 * (lo + hi));
}

}  // namespace sipdem
