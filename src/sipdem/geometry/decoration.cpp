#include "sipdem/geometry/decoration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sipdem {

Decoration decorate(const ShapeDef& shape, double diameter, Placement placement) {
  Decoration d;
  if (shape.sides == 0) {
    const double r = std::sqrt(shape.area / std::numbers::pi);
    d.subspheres.push_back({{0.0, 0.0}, r});
    d.max_reach = r;
    return d;
  }
  std::vector<Vec2> v = regular_polygon_vertices(shape.sides, shape.area);
  if (placement == Placement::inset) {
    // Move every side inward by r_s: the vertex moves by r_s / cos(pi/N) along its radius.
    const double scale_to = 0.5 * diameter / std::cos(std::numbers::pi / shape.sides);
    for (Vec2& p : v) p = p * ((norm(p) - scale_to) / norm(p));
  }
  const double side = norm(v[1] - v[0]);
  // ceil(L/d_s) equal gaps per side, so the spacing is <= d_s (never more).
  const int gaps = std::max(1, static_cast<int>(std::ceil(side / diameter - 1e-12)));
  d.per_side = gaps + 1;
  const size_t n = v.size();
  for (size_t k = 0; k < n; ++k) {
    const Vec2 a = v[k], b = v[(k + 1) % n];
    for (int g = 0; g < gaps; ++g) {  // the vertex at a, then the interior points; b is next side's
      const double s = static_cast<double>(g) / gaps;
      d.subspheres.push_back({a + (b - a) * s, 0.5 * diameter});
    }
  }
  for (const SubSphere& s : d.subspheres) d.max_reach = std::max(d.max_reach, norm(s.offset) + s.radius);
  return d;
}

std::string to_string(Placement p) { return p == Placement::inset ? "inset" : "on_border"; }

}  // namespace sipdem
