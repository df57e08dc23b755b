#pragma once
// The SIPHPM decoration of a host's border dOmega by sub-spheres S_{i,m} (paper sec. 2.1,
// Fig. 1a): one sub-sphere at every vertex, and evenly spaced ones along each side with
// spacing <= d_s, so the sub-sphere chain covers the border without gaps a neighbour's
// sub-sphere could slip through.
#include <string>
#include <vector>

#include "sipdem/geometry/polygon.hpp"

namespace sipdem {

// Where the sub-sphere centres lie. The cover's envelope is the centre polygon dilated by
// r_s = d_s/2 (rounded corners), of area A_c + P_c r_s + pi r_s^2.
enum class Placement {
  on_border,   // centres on the polygon border (the paper's S in dOmega)
  inset,       // centres on the polygon inset by d_s/2: the envelope's flat sides are the polygon's
  equal_area,  // centres on the polygon moved inward (a regular one: similar, concentric) so that the envelope's area is A
};

// How a circle is covered: one disc of the full area-equivalent diameter (the paper's), or
// a ring of sub-spheres of diameter d_s placed like a polygon's (the like-for-like control).
enum class CircleCover { disc, ring };

struct SubSphere {
  Vec2 offset;    // body-frame position relative to the host centroid, m
  double radius;  // m
};

struct Decoration {
  std::vector<SubSphere> subspheres;
  double max_reach = 0.0;   // max |offset| + radius: bounding radius of the host, m
  int per_side = 0;         // sub-spheres on the longest straight run of the border (a regular polygon's side),
                            // both ends included (0 for a disc circle)
};

// For polygons, diameter is d_s. A circle is, by default, one disc of the full
// area-equivalent diameter (no sub-spheres): the same contact code path serves it. A ring
// circle's centres are the vertices of a regular n-gon of circumradius R_c, n the fewest
// with spacing 2 R_c sin(pi/n) <= d_s: R_c = R (on_border), R - r_s (inset), or the R_c
// whose n-gon dilated by r_s has area A (equal_area).
// An outline's centres lie on the outline (on_border), on its true inward offset by d_s/2
// (inset) or on the inward offset whose dilation by d_s/2 has area A (equal_area,
// simple_polygon.hpp), every side with its own equal spacing.
// Neighbouring centres are at most `spacing` d_s apart (spacing in (0, 1]; 1 is the
// paper's cover, smaller values give finer, smoother covers).
Decoration decorate(const ShapeDef& shape, double diameter, Placement placement,
                    CircleCover circle = CircleCover::disc, double spacing = 1.0);

// Circumradius R_c of the regular n-gon whose dilation by r (rounded corners) has area A:
// the positive root of (n/2) sin(2 pi/n) R_c^2 + 2 n sin(pi/n) r R_c + pi r^2 = A.
// Requires A > pi r^2.
double circumradius_for_dilated_area(int sides, double rounding, double area);

std::string to_string(Placement p);
std::string to_string(CircleCover c);

}  // namespace sipdem
