#include "sipdem/measure/outline.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "sipdem/geometry/cover.hpp"
#include "sipdem/geometry/polygon.hpp"

namespace sipdem {

std::vector<std::vector<Vec2>> shape_outlines(const World& w, AreaBasis basis) {
  std::vector<std::vector<Vec2>> out;
  out.reserve(w.shapes.size());
  for (const HostShape& s : w.shapes) {
    const double area = basis == AreaBasis::envelope ? cover_geometry(s.decoration).envelope_area : s.shape.area;
    if (s.shape.outline.empty()) {
      const int sides = s.shape.sides == 0 ? circle_outline_sides : s.shape.sides;
      out.push_back(regular_polygon_vertices(sides, area));
    } else {  // the outline scaled to the area about its centroid
      std::vector<Vec2> v = s.shape.outline;
      const double scale = std::sqrt(area / s.shape.area);
      for (Vec2& p : v) p = p * scale;
      out.push_back(std::move(v));
    }
  }
  return out;
}

std::vector<double> outline_extents(const std::vector<std::vector<Vec2>>& body) {
  std::vector<double> extent(body.size(), 0.0);
  for (size_t k = 0; k < body.size(); ++k)
    for (Vec2 v : body[k]) extent[k] = std::max(extent[k], norm(v));
  return extent;
}

void host_outline(const World& w, const std::vector<std::vector<Vec2>>& body, size_t i, std::vector<Vec2>& out) {
  const Hosts& h = w.hosts;
  const Rotation r = host_rotation(h.angle[i]);
  const Vec2 X{h.x[i], h.y[i]};
  for (Vec2 v : body[static_cast<size_t>(h.shape[i])]) out.push_back(X + rotate(v, r.cos, r.sin));
}

std::vector<size_t> hosts_above(const Hosts& h, double y_floor) {
  std::vector<size_t> out;
  out.reserve(h.size());
  for (size_t i = 0; i < h.size(); ++i)
    if (h.y[i] >= y_floor) out.push_back(i);
  return out;
}

}  // namespace sipdem
