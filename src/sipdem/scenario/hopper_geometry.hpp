#pragma once
// The 2D hopper of the paper (sec. 2.2, Fig. 1c): orifice of width D_o centred at x = 0
// in the plane y = 0, two bottom walls inclined at the base angle alpha from the
// horizontal running from the orifice edges (+-D_o/2, 0) up to the side walls at
// x = +-W/2, vertical side walls up to y = H, and a plug across the orifice. At base angle
// 0 the bottom walls are the floor of a flat-bottomed silo. An obstacle ([obstacle]) is
// one more wall above the orifice: a disc wall, or a horizontal segment.
#include <vector>

#include "sipdem/scenario/hopper_case.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

struct HopperGeometry {
  double width = 0.2, height = 0.65, orifice = 0.025;
  double alpha = 1.2217;   // rad
  double y_shoulder = 0.0; // where the inclined walls meet the side walls, m
  ObstacleDef obstacle;

  explicit HopperGeometry(const HopperDef& d, const ObstacleDef& o = {});

  // Interior width at height y (0 below the orifice plane).
  double interior_width(double y) const;
  // Interior area between y = 0 and y.
  double interior_area_below(double y) const;
  // Height at which the interior area below reaches `area`.
  double height_for_area(double area) const;

  // The lowest centre height at which a disc of radius r centred at x stands clear of the
  // inclined walls (r on a flat floor; may be below 0 above the orifice).
  double lowest_clear_centre(double x, double r) const;

  // Distance from p to the obstacle's surface (infinity without one; < 0 inside it).
  double obstacle_clearance(Vec2 p) const;

  // Walls: 0 left incline, 1 right incline, 2 left side, 3 right side, 4 plug, 5 the
  // obstacle (if any).
  std::vector<Wall> walls(double wall_friction) const;
  static constexpr int left_bottom_wall = 0, right_bottom_wall = 1;
  static constexpr int plug_wall = 4;
  static constexpr int obstacle_wall = 5;
};

}  // namespace sipdem
