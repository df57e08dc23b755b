#pragma once
// Whether a point lies inside a polygon (any orientation), by the even-odd rule: an
// independent check for the geometry tests.
#include <vector>

#include "sipdem/geometry/vec2.hpp"

namespace sipdem {

inline bool inside_polygon(Vec2 q, const std::vector<Vec2>& v) {
  bool in = false;
  for (size_t k = 0, j = v.size() - 1; k < v.size(); j = k++)
    if ((v[k].y > q.y) != (v[j].y > q.y) && q.x < (v[j].x - v[k].x) * (q.y - v[k].y) / (v[j].y - v[k].y) + v[k].x)
      in = !in;
  return in;
}

}  // namespace sipdem
