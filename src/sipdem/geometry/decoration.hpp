#pragma once
// The SIPHPM decoration of a host's border dOmega by sub-spheres S_{i,m} (paper sec. 2.1,
// Fig. 1a): one sub-sphere at every vertex, and evenly spaced ones along each side with
// spacing <= d_s, so the sub-sphere chain covers the border without gaps a neighbour's
// sub-sphere could slip through.
#include <string>
#include <vector>

#include "sipdem/geometry/polygon.hpp"

namespace sipdem {

enum class Placement {
  on_border,  // centres on the polygon border (the paper's S in dOmega)
  inset,      // centres on the polygon inset by d_s/2: the outer envelope is the polygon
};

struct SubSphere {
  Vec2 offset;    // body-frame position relative to the host centroid, m
  double radius;  // m
};

struct Decoration {
  std::vector<SubSphere> subspheres;
  double max_reach = 0.0;   // max |offset| + radius: bounding radius of the host, m
  int per_side = 0;         // sub-spheres on one side, both vertices included (0 for a circle)
};

// A circle is one disc of the full area-equivalent diameter (no sub-spheres): the same
// contact code path serves it. For polygons, diameter is d_s.
Decoration decorate(const ShapeDef& shape, double diameter, Placement placement);

std::string to_string(Placement p);

}  // namespace sipdem
