#include "sipdem/geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sipdem/geometry/simple_polygon.hpp"

namespace sipdem {

namespace {
constexpr double pi = std::numbers::pi;

// R from A = (N/2) R^2 sin(2 pi / N).
double circumradius_for_area(int sides, double area) {
  return std::sqrt(2.0 * area / (sides * std::sin(2.0 * pi / sides)));
}
}  // namespace

std::vector<Vec2> regular_polygon_vertices(int sides, double area) {
  return regular_polygon_with_circumradius(sides, circumradius_for_area(sides, area));
}

std::vector<Vec2> regular_polygon_with_circumradius(int sides, double r) {
  // Vertex k at angle -pi/2 - pi/N + 2 pi k / N puts vertices 0 and 1 symmetric about
  // the -y axis: side 0 is horizontal and at the bottom.
  std::vector<Vec2> v(static_cast<size_t>(sides));
  for (int k = 0; k < sides; ++k) {
    const double a = -pi / 2.0 - pi / sides + 2.0 * pi * k / sides;
    v[static_cast<size_t>(k)] = {r * std::cos(a), r * std::sin(a)};
  }
  return v;
}

ShapeDef make_outline_shape(std::vector<Vec2> v, double area) {
  if (polygon_area(v) < 0.0) std::reverse(v.begin(), v.end());
  const Vec2 c = polygon_centroid(v);
  const double scale = std::sqrt(area / polygon_area(v));
  for (Vec2& p : v) p = (p - c) * scale;
  const int n = static_cast<int>(v.size());
  return {n, area, std::move(v)};
}

ShapeDef make_rectangle_shape(double aspect_ratio, double area) {
  const double b = std::sqrt(area / aspect_ratio), a = aspect_ratio * b;
  return make_outline_shape({{-0.5 * a, -0.5 * b}, {0.5 * a, -0.5 * b}, {0.5 * a, 0.5 * b}, {-0.5 * a, 0.5 * b}}, area);
}

std::vector<Vec2> shape_vertices(const ShapeDef& shape) {
  if (!shape.outline.empty()) return shape.outline;
  if (shape.sides == 0) return {};
  return regular_polygon_vertices(shape.sides, shape.area);
}

ShapeProperties shape_properties(const ShapeDef& shape) {
  ShapeProperties p;
  p.sides = shape.sides;
  p.area = shape.area;
  p.equivalent_diameter = std::sqrt(4.0 * shape.area / pi);
  if (!shape.outline.empty()) {
    const std::vector<Vec2>& v = shape.outline;
    p.inradius = std::numeric_limits<double>::infinity();
    p.side = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < v.size(); ++k) {
      const Vec2 a = v[k], b = v[(k + 1) % v.size()];
      const double len = norm(b - a);
      p.circumradius = std::max(p.circumradius, norm(a));
      p.side = std::min(p.side, len);
      p.inradius = std::min(p.inradius, std::abs(cross(b - a, a)) / len);
    }
    p.perimeter = polygon_perimeter(v);
    p.polar_moment_per_area = polygon_polar_moment(v) / polygon_area(v);
  } else if (shape.sides == 0) {
    const double r = std::sqrt(shape.area / pi);
    p.circumradius = r;
    p.inradius = r;
    p.perimeter = 2.0 * pi * r;
    p.polar_moment_per_area = 0.5 * r * r;
  } else {
    const int n = shape.sides;
    const double r = circumradius_for_area(n, shape.area);
    p.circumradius = r;
    p.inradius = r * std::cos(pi / n);
    p.side = 2.0 * r * std::sin(pi / n);
    p.perimeter = n * p.side;
    // Regular N-gon about its centre: J/A = (R^2 / 6) (1 + 2 cos^2(pi/N)); tends to R^2/2.
    const double c = std::cos(pi / n);
    p.polar_moment_per_area = r * r / 6.0 * (1.0 + 2.0 * c * c);
  }
  if (shape.sides != 0) {
    const std::vector<Vec2> hull = convex_hull(shape_vertices(shape));
    p.aspect_ratio = bounding_aspect_ratio(hull);
    p.convexity = shape.area / polygon_area(hull);
    p.circularity = p.equivalent_diameter / (2.0 * p.circumradius);
  }
  p.hydraulic_diameter = 4.0 * shape.area / p.perimeter;
  p.roundness = 4.0 * pi * shape.area / (p.perimeter * p.perimeter);
  return p;
}

double polygon_area(const std::vector<Vec2>& v) {
  double a = 0.0;
  for (size_t k = 0; k < v.size(); ++k) a += cross(v[k], v[(k + 1) % v.size()]);
  return 0.5 * a;
}

Vec2 polygon_centroid(const std::vector<Vec2>& v) {
  Vec2 c;
  double a = 0.0;
  for (size_t k = 0; k < v.size(); ++k) {
    const Vec2 p = v[k], q = v[(k + 1) % v.size()];
    const double w = cross(p, q);
    a += w;
    c += (p + q) * w;
  }
  return c * (1.0 / (3.0 * a));
}

double polygon_perimeter(const std::vector<Vec2>& v) {
  double p = 0.0;
  for (size_t k = 0; k < v.size(); ++k) p += norm(v[(k + 1) % v.size()] - v[k]);
  return p;
}

double polygon_polar_moment(const std::vector<Vec2>& v) {
  // J_origin = (1/12) sum cross(p,q) (p.p + p.q + q.q); shift to the centroid by parallel axes.
  double j = 0.0;
  for (size_t k = 0; k < v.size(); ++k) {
    const Vec2 p = v[k], q = v[(k + 1) % v.size()];
    j += cross(p, q) * (dot(p, p) + dot(p, q) + dot(q, q));
  }
  j /= 12.0;
  const Vec2 c = polygon_centroid(v);
  return j - polygon_area(v) * dot(c, c);
}

}  // namespace sipdem
