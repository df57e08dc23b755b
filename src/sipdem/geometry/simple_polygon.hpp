#pragma once
// Simple polygons of any outline, convex or concave: the checks that an outline is one,
// its true inward offset (every side moved inward by the same distance, mitred corners,
// reflex ones included) and the area of its dilation by a disc.
#include <optional>
#include <string>
#include <vector>

#include "sipdem/geometry/vec2.hpp"

namespace sipdem {

// What is wrong with an outline, at which vertex (0-based; the message's words name no
// vertex, the caller does).
struct OutlineFault {
  size_t vertex = 0;
  std::string what;
};

// The first fault of a vertex list as a simple polygon: fewer than 3 vertices, a vertex
// repeated (equal to another one, within 1e-9 of the outline's size), zero area, or two
// sides that cross or touch (the outline intersects itself or folds back on itself).
// Three or more collinear vertices in a row are allowed.
std::optional<OutlineFault> outline_fault(const std::vector<Vec2>& vertices);

// The counter-clockwise polygon with every side moved inward by h: vertex k moves by
// h (n_a + n_b) / (1 + n_a . n_b), n_a and n_b the inward unit normals of its two sides.
std::vector<Vec2> inward_offset(const std::vector<Vec2>& ccw, double h);

// Why the inward offset by h is no longer the outline shrunk (a side turned round or
// vanished, or the offset crosses itself: a part of the outline thinner than 2 h), at the
// vertex where it shows; nothing if it is.
std::optional<OutlineFault> offset_fault(const std::vector<Vec2>& ccw, double h);

// The convex hull, counter-clockwise (Andrew's monotone chain; collinear points dropped).
std::vector<Vec2> convex_hull(std::vector<Vec2> points);

// Long side over short side of the smallest-area rectangle around a convex polygon (one
// of its sides lies on a hull side).
double bounding_aspect_ratio(const std::vector<Vec2>& hull);

// The signed turn at each vertex of a counter-clockwise polygon, in (-pi, pi]: positive
// at a convex corner, negative at a reflex one, zero where the outline runs straight on.
std::vector<double> turning_angles(const std::vector<Vec2>& ccw);
bool is_convex(const std::vector<Vec2>& ccw);

// Area of the polygon dilated by a disc of radius r (Minkowski sum): A + P r + pi r^2 at
// convex corners, less r^2 (tan(t/2) - t/2) at each reflex corner of turn -t, where the
// two sides' strips overlap. Exact while no two non-neighbouring strips meet (r below
// half the narrowest notch).
double outline_dilated_area(const std::vector<Vec2>& ccw, double r);

// The inward offset of the outline whose dilation by r has the outline's own area A:
// inward_offset(ccw, h) with the h in [0, r] that solves outline_dilated_area(., r) = A, by
// bisection (the dilated area falls as h grows).
std::vector<Vec2> equal_area_offset(const std::vector<Vec2>& ccw, double r);

}  // namespace sipdem
