#include "sipdem/geometry/decoration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sipdem/geometry/simple_polygon.hpp"

namespace sipdem {

namespace {
constexpr double pi = std::numbers::pi;

// Sides whose chord spacing 2 R_c sin(pi/n) exceeds d_s by more than this relative
// rounding get one more sub-sphere (as the per-side gap count below).
constexpr double spacing_slack = 1e-12;

// The ring of a circle: a regular n-gon of centres with one sub-sphere per vertex.
std::vector<Vec2> ring_centres(double area, double diameter, Placement placement, double max_spacing) {
  const double R = std::sqrt(area / pi), rs = 0.5 * diameter;
  const auto radius = [&](int n) {
    if (placement == Placement::equal_area) return circumradius_for_dilated_area(n, rs, area);
    return placement == Placement::inset ? R - rs : R;
  };
  // Start from the fewest sides the smooth ring radius allows; equal_area's R_c shrinks
  // as n grows, so stepping n up until the chord fits ends.
  const double start = placement == Placement::equal_area ? R - rs : radius(3);
  int n = std::max(3, static_cast<int>(std::floor(pi / std::asin(std::min(1.0, max_spacing / (2.0 * start))))));
  while (2.0 * radius(n) * std::sin(pi / n) / max_spacing - spacing_slack > 1.0) ++n;
  return regular_polygon_with_circumradius(n, radius(n));
}
}  // namespace

double circumradius_for_dilated_area(int sides, double rounding, double area) {
  const double a2 = 0.5 * sides * std::sin(2.0 * pi / sides);  // A_c = a2 R_c^2
  const double p1 = 2.0 * sides * std::sin(pi / sides);        // P_c = p1 R_c
  const double c = area - pi * rounding * rounding;
  // The root 2c / (b + sqrt(b^2 + 4 a2 c)) of a2 x^2 + b x - c: no cancellation.
  const double b = p1 * rounding;
  return 2.0 * c / (b + std::sqrt(b * b + 4.0 * a2 * c));
}

Decoration decorate(const ShapeDef& shape, double diameter, Placement placement, CircleCover circle, double spacing) {
  const double max_spacing = spacing * diameter;
  Decoration d;
  if (shape.sides == 0 && circle == CircleCover::disc) {
    const double r = std::sqrt(shape.area / pi);
    d.subspheres.push_back({{0.0, 0.0}, r});
    d.max_reach = r;
    return d;
  }
  std::vector<Vec2> v;
  const double rs = 0.5 * diameter;
  if (shape.sides == 0) {
    v = ring_centres(shape.area, diameter, placement, max_spacing);
  } else if (!shape.outline.empty()) {
    v = placement == Placement::equal_area ? equal_area_offset(shape.outline, rs)
        : placement == Placement::inset    ? inward_offset(shape.outline, rs)
                                           : shape.outline;
  } else if (placement == Placement::equal_area) {
    v = regular_polygon_with_circumradius(shape.sides, circumradius_for_dilated_area(shape.sides, rs, shape.area));
  } else {
    v = regular_polygon_vertices(shape.sides, shape.area);
    if (placement == Placement::inset) {
      // Move every side inward by r_s: the vertex moves by r_s / cos(pi/N) along its radius.
      const double scale_to = rs / std::cos(pi / shape.sides);
      for (Vec2& p : v) p = p * ((norm(p) - scale_to) / norm(p));
    }
  }
  // Each side gets ceil(L / (spacing d_s)) equal gaps of its own, so the spacing is <=
  // spacing d_s (never more). A straight run is a chain of sides that continue in one
  // direction (a digitised outline's collinear vertices); per_side is the longest's count.
  const size_t n = v.size();
  const auto straight_on = [](Vec2 e, Vec2 f) {
    return std::abs(cross(e, f)) <= 1e-9 * norm(e) * norm(f) && dot(e, f) > 0.0;
  };
  int run = 0, first_run = -1;
  Vec2 run_dir;
  for (size_t k = 0; k < n; ++k) {
    const Vec2 a = v[k], b = v[(k + 1) % n];
    const Vec2 e = b - a;
    const int gaps = std::max(1, static_cast<int>(std::ceil(norm(e) / max_spacing - spacing_slack)));
    for (int g = 0; g < gaps; ++g) {  // the vertex at a, then the interior points; b is next side's
      const double s = static_cast<double>(g) / gaps;
      d.subspheres.push_back({a + (b - a) * s, rs});
    }
    const bool on = k > 0 && straight_on(run_dir, e);
    if (!on && k > 0 && first_run < 0) first_run = run;
    run = on ? run + gaps : gaps;
    run_dir = e;
    d.per_side = std::max(d.per_side, run + 1);
  }
  // The run through vertex 0 continues the last one.
  if (first_run >= 0 && straight_on(run_dir, v[1] - v[0]))
    d.per_side = std::max(d.per_side, run + first_run + 1);
  for (const SubSphere& s : d.subspheres) d.max_reach = std::max(d.max_reach, norm(s.offset) + s.radius);
  return d;
}

std::string to_string(Placement p) {
  switch (p) {
    case Placement::inset: return "inset";
    case Placement::equal_area: return "equal_area";
    default: return "on_border";
  }
}

std::string to_string(CircleCover c) { return c == CircleCover::ring ? "ring" : "disc"; }

}  // namespace sipdem
