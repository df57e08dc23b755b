#include "sipdem/scenario/hopper_geometry.hpp"

#include <cmath>
#include <numbers>

namespace sipdem {

HopperGeometry::HopperGeometry(const HopperDef& d)
    : width(d.width), height(d.height), orifice(d.orifice), alpha(d.base_angle * std::numbers::pi / 180.0) {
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
  double a = orifice * yf + yf * yf / std::tan(alpha);  // trapezoid of the funnel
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

std::vector<Wall> HopperGeometry::walls(double wall_friction) const {
  const double h = 0.5 * width, o = 0.5 * orifice;
  return {
      {{-o, 0.0}, {-h, y_shoulder}, wall_friction, true},
      {{o, 0.0}, {h, y_shoulder}, wall_friction, true},
      {{-h, y_shoulder}, {-h, height}, wall_friction, true},
      {{h, y_shoulder}, {h, height}, wall_friction, true},
      {{-o, 0.0}, {o, 0.0}, wall_friction, true},
  };
}

}  // namespace sipdem
