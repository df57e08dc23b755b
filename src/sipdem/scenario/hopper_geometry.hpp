#pragma once
// The 2D hopper of the paper (sec. 2.2, Fig. 1c): orifice of width D_o centred at x = 0
// in the plane y = 0, two bottom walls inclined at the base angle alpha from the
// horizontal running from the orifice edges (+-D_o/2, 0) up to the side walls at
// x = +-W/2, vertical side walls up to y = H, and a plug across the orifice.
#include <vector>

#include "sipdem/scenario/hopper_case.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

struct HopperGeometry {
  double width = 0.2, height = 0.65, orifice = 0.025;
  double alpha = 1.2217;   // rad
  double y_shoulder = 0.0; // where the inclined walls meet the side walls, m

  explicit HopperGeometry(const HopperDef& d);

  // Interior width at height y (0 below the orifice plane).
  double interior_width(double y) const;
  // Interior area between y = 0 and y.
  double interior_area_below(double y) const;
  // Height at which the interior area below reaches `area`.
  double height_for_area(double area) const;

  // Walls: 0 left incline, 1 right incline, 2 left side, 3 right side, 4 plug.
  std::vector<Wall> walls(double wall_friction) const;
  static constexpr int plug_wall = 4;
};

}  // namespace sipdem
