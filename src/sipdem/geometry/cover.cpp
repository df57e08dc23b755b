#include "sipdem/geometry/cover.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sipdem {

double scallop_area(double spacing, double radius) {
  const double h = 0.5 * spacing, r = radius;
  return 2.0 * (r * h - 0.5 * h * std::sqrt(r * r - h * h) - 0.5 * r * r * std::asin(h / r));
}

CoverGeometry cover_geometry(const Decoration& d) {
  CoverGeometry g;
  const auto& s = d.subspheres;
  if (s.size() == 1) {
    g.envelope_area = g.union_area = std::numbers::pi * s[0].radius * s[0].radius;
  } else {
    const double r = s[0].radius;
    double twice_area = 0.0, perimeter = 0.0, scallops = 0.0, largest = 0.0, reflex = 0.0;
    const size_t n = s.size();
    for (size_t k = 0; k < n; ++k) {
      const Vec2 a = s[k].offset, b = s[(k + 1) % n].offset, c = s[(k + 2) % n].offset;
      const double spacing = norm(b - a);
      twice_area += cross(a, b);
      perimeter += spacing;
      scallops += scallop_area(spacing, r);
      largest = std::max(largest, spacing);
      const double turn = std::atan2(cross(b - a, c - b), dot(b - a, c - b));
      if (turn < -1e-9) reflex += std::tan(-0.5 * turn) + 0.5 * turn;  // straight on: no turn
    }
    const double convex_envelope = 0.5 * twice_area + perimeter * r + std::numbers::pi * r * r;
    g.envelope_area = reflex > 0.0 ? convex_envelope - r * r * reflex : convex_envelope;
    g.union_area = convex_envelope - scallops;
    g.per_side = d.per_side;
    const double half_over_d = largest / (4.0 * r);  // s / (2 d_s)
    g.spacing_over_ds = largest / (2.0 * r);
    g.groove_angle = std::asin(half_over_d);
    g.groove_depth_over_ds = 1.0 - std::sqrt(1.0 - half_over_d * half_over_d);
  }
  g.envelope_equivalent_diameter = std::sqrt(4.0 * g.envelope_area / std::numbers::pi);
  return g;
}

}  // namespace sipdem
