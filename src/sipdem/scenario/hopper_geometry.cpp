#include "sipdem/scenario/hopper_geometry.hpp"

#include <cmath>
#include <numbers>

#include "sipdem/neighbor/neighbor_list.hpp"

namespace sipdem {

HopperGeometry::HopperGeometry(const HopperDef& d, const ObstacleDef& o)
    : width(d.width), height(d.height), orifice(d.orifice), alpha(d.base_angle * std::numbers::pi / 180.0),
      obstacle(o) {
  y_shoulder = 0.5 * (width - orifice) * std::tan(alpha);
}

double HopperGeometry::interior_width(double y) const {
  if (y < 0.0) return 0.0;
  if (y >= y_shoulder) return width;
  return orifice + 2.0 * y / std::tan(alpha);
}

double HopperGeometry::interior_area_below(double y) const {
  if (y <= 0.0) return 0.0;
  const double yf = std::min(y, y_shoulder);
  double a = yf > 0.0 ? orifice * yf + yf * yf / std::tan(alpha) : 0.0;  // trapezoid of the funnel (none if flat)
  if (y > y_shoulder) a += width * (y - y_shoulder);
  return a;
}

double HopperGeometry::height_for_area(double area) const {
  const double funnel = interior_area_below(y_shoulder);
  if (area >= funnel) return y_shoulder + (area - funnel) / width;
  // Solve y^2 / tan(alpha) + D y = area.
  const double a = 1.0 / std::tan(alpha);
  return (-orifice + std::sqrt(orifice * orifice + 4.0 * a * area)) / (2.0 * a);
}

// The centre's distance to an inclined wall is (D/2 + y cot(alpha) - |x|) sin(alpha); it equals r at
// y = (|x| + r / sin(alpha) - D/2) tan(alpha).
double HopperGeometry::lowest_clear_centre(double x, double r) const {
  if (alpha == 0.0) return r;
  return (std::abs(x) + r / std::sin(alpha) - 0.5 * orifice) * std::tan(alpha);
}

double HopperGeometry::obstacle_clearance(Vec2 p) const {
  if (obstacle.shape == ObstacleShape::none) return INFINITY;
  const Wall w = walls(0.0)[obstacle_wall];
  const Vec2 d = p - closest_point_on_segment(p, w.a, w.b);
  return std::sqrt(dot(d, d)) - w.radius;
}

std::vector<Wall> HopperGeometry::walls(double wall_friction) const {
  const double h = 0.5 * width, o = 0.5 * orifice;
  std::vector<Wall> w = {
      {{-o, 0.0}, {-h, y_shoulder}, wall_friction, true},
      {{o, 0.0}, {h, y_shoulder}, wall_friction, true},
      {{-h, y_shoulder}, {-h, height}, wall_friction, true},
      {{h, y_shoulder}, {h, height}, wall_friction, true},
      {{-o, 0.0}, {o, 0.0}, wall_friction, true},
  };
  const Vec2 c{0.0, obstacle.height};
  if (obstacle.shape == ObstacleShape::disc) w.push_back({c, c, wall_friction, true, 0.5 * obstacle.diameter});
  if (obstacle.shape == ObstacleShape::segment) {
    const Vec2 half{0.5 * obstacle.length, 0.0};
    w.push_back({c - half, c + half, wall_friction, true});
  }
  return w;
}

}  // namespace sipdem
