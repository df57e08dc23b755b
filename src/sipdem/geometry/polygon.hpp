#pragma once
// Shapes of the host particles: equal-area regular N-gons and circles (paper Fig. 1b),
// rectangles and any simple polygon (an outline), their mass properties, and the shape
// descriptors the study reports.
#include <vector>

#include "sipdem/geometry/vec2.hpp"

namespace sipdem {

// A regular polygon is given by its side count, a circle has sides == 0, and any other
// shape by its outline: a simple polygon, counter-clockwise about its centroid at the
// origin, of area `area` (make_outline_shape), with sides its vertex count.
struct ShapeDef {
  int sides = 6;       // 3..64 for regular polygons, 0 for a circle, the vertex count of an outline
  double area = 6.5e-6;  // m^2, the paper's A_p
  std::vector<Vec2> outline = {};  // m; empty for regular polygons and circles
};

// The outline's shape: the vertices (any orientation, any position, any scale; a simple
// polygon, see outline_check.hpp) turned counter-clockwise, centred on their centroid and
// scaled to `area`.
ShapeDef make_outline_shape(std::vector<Vec2> vertices, double area);
// A rectangle of the given area whose long side, aspect_ratio (>= 1) times the short one,
// lies along x: at angle 0 it rests on a long side.
ShapeDef make_rectangle_shape(double aspect_ratio, double area);

// The vertices of a polygon shape, counter-clockwise about the centroid: the outline, or
// regular_polygon_vertices for a regular one. Empty for a circle.
std::vector<Vec2> shape_vertices(const ShapeDef& shape);

struct ShapeProperties {
  int sides = 0;
  double area = 0.0;                // m^2
  double circumradius = 0.0;        // m, the farthest vertex from the centroid (radius for a circle)
  double inradius = 0.0;            // m, apothem (radius for a circle); an outline's nearest side line to the centroid
  double side = 0.0;                // m (0 for a circle; an outline's shortest side)
  double perimeter = 0.0;           // m
  double equivalent_diameter = 0.0; // sqrt(4A/pi), m
  double hydraulic_diameter = 0.0;  // D_h = 4A/P, m
  double roundness = 0.0;           // 4 pi A / P^2, 1 for a circle
  double polar_moment_per_area = 0.0;  // J/A = integral of r^2 dA / A about the centroid, m^2
  double aspect_ratio = 1.0;        // long over short side of the smallest-area bounding rectangle
  double convexity = 1.0;           // A / A_hull (solidity): 1 for a convex shape
  double circularity = 1.0;         // d_eq / (2 circumradius): the area's circle over the centroid's enclosing one
};

// Vertices counter-clockwise about the centroid at the origin, one side lying flat at
// the bottom (a flat face down at angle 0, so a pour with zero rotation rests on a side).
std::vector<Vec2> regular_polygon_vertices(int sides, double area);
// The same layout for a given circumradius, m.
std::vector<Vec2> regular_polygon_with_circumradius(int sides, double circumradius);

// Exact properties of the regular polygon (or circle) of the given area by the closed
// forms, of an outline by the sums below.
ShapeProperties shape_properties(const ShapeDef& shape);

// Area (signed: > 0 counter-clockwise), polar second moment about the centroid and
// centroid of any simple polygon, by the shoelace-type sums.
double polygon_area(const std::vector<Vec2>& vertices);
double polygon_polar_moment(const std::vector<Vec2>& vertices);  // about the centroid
Vec2 polygon_centroid(const std::vector<Vec2>& vertices);
double polygon_perimeter(const std::vector<Vec2>& vertices);

}  // namespace sipdem
