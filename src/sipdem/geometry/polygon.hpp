#pragma once
// Shapes of the host particles: equal-area regular N-gons and circles (paper Fig. 1b),
// their mass properties, and the shape descriptors the study reports.
#include <vector>

#include "sipdem/geometry/vec2.hpp"

namespace sipdem {

// A regular polygon is given by its side count; a circle has sides == 0.
struct ShapeDef {
  int sides = 6;       // 3..64 for polygons, 0 for a circle
  double area = 6.5e-6;  // m^2, the paper's A_p
};

struct ShapeProperties {
  int sides = 0;
  double area = 0.0;                // m^2
  double circumradius = 0.0;        // m (radius for a circle)
  double inradius = 0.0;            // m, apothem (radius for a circle)
  double side = 0.0;                // m (0 for a circle)
  double perimeter = 0.0;           // m
  double equivalent_diameter = 0.0; // sqrt(4A/pi), m
  double hydraulic_diameter = 0.0;  // D_h = 4A/P, m
  double roundness = 0.0;           // 4 pi A / P^2, 1 for a circle
  double polar_moment_per_area = 0.0;  // J/A = integral of r^2 dA / A about the centroid, m^2
};

// Vertices counter-clockwise about the centroid at the origin, one side lying flat at
// the bottom (a flat face down at angle 0, so a pour with zero rotation rests on a side).
std::vector<Vec2> regular_polygon_vertices(int sides, double area);
// The same layout for a given circumradius, m.
std::vector<Vec2> regular_polygon_with_circumradius(int sides, double circumradius);

// Exact properties of the regular polygon (or circle) of the given area.
ShapeProperties shape_properties(const ShapeDef& shape);

// Area and polar second moment (about the centroid) of any simple polygon, by the
// shoelace-type sums; used to check the closed forms above.
double polygon_area(const std::vector<Vec2>& vertices);
double polygon_polar_moment(const std::vector<Vec2>& vertices);  // about the centroid
Vec2 polygon_centroid(const std::vector<Vec2>& vertices);

}  // namespace sipdem
