#pragma once
// Coarse-grained fields on a regular grid: solid fraction (and voidage = 1 - solid
// fraction) from the exact area of each polygon inside each cell (Sutherland-Hodgman
// clipping of the outline against the cell rectangle, not centroid counting), the
// mass-weighted velocity and the granular temperature.
//
// Each host contributes to a cell with the weight w_ic = M_i * (area of i inside c) / A_i
// and its centroid velocity V_i (rotation is not spread over the outline). Per cell c:
//   u_c = sum_i w_ic V_i / sum_i w_ic,
//   T_c = sum_i w_ic |V_i - u_c|^2 / (2 sum_i w_ic)   (2D, per translational degree of freedom).
// Cells with no solid have u = 0 and T = 0.
#include <vector>

#include "sipdem/geometry/vec2.hpp"
#include "sipdem/measure/outline.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

// The field cell of a hopper run is this many area-equivalent diameters wide: large
// enough to hold a few grains, small enough to resolve the orifice (D_o / d_eq = 8.7
// for the defaults, so about four cells across the orifice).
inline constexpr double field_cell_diameters = 2.0;

// Cell (ix, iy) covers origin + cell * ([ix, ix + 1) x [iy, iy + 1)); index iy * nx + ix.
struct Grid {
  Vec2 origin;
  double cell = 1.0;  // m
  int nx = 0, ny = 0;
  size_t size() const { return static_cast<size_t>(nx) * static_cast<size_t>(ny); }
};

// The grid of a hopper of interior width W and height H: square cells of
// field_cell_diameters * d_eq, symmetric about x = 0, from a few cells below the orifice
// (the jet down to the exit line) to the top of the bin.
Grid hopper_field_grid(double width, double height, double d_eq);

struct Fields {
  Grid grid;
  std::vector<double> solid_fraction;  // solid area / cell area, nominal area basis
  std::vector<double> envelope_solid_fraction;  // the same on the envelope basis (outline.hpp)
  std::vector<double> vx, vy;          // mass-weighted velocity u_c, m/s
  std::vector<double> temperature;     // T_c, m^2/s^2
  std::vector<double> mass;            // sum of w_ic, kg (per thickness t)
};

// Area of the polygon (either orientation) inside the rectangle [lo, hi].
double clipped_area(const std::vector<Vec2>& polygon, Vec2 lo, Vec2 hi);

// The fields of the listed hosts.
Fields coarse_grain(const World& w, const std::vector<size_t>& hosts, const Grid& grid);

// 1 - (solid area inside [lo, hi]) / (box area), over all hosts of the world.
double box_voidage(const World& w, Vec2 lo, Vec2 hi, AreaBasis basis = AreaBasis::nominal);

// Voidage of the box just above the orifice: |x| < D_o / 2, 0 < y < D_o.
double orifice_voidage(const World& w, double orifice, AreaBasis basis = AreaBasis::nominal);

// Time average of fields on one grid: the mean solid fractions per frame, the velocity
// weighted by the mass over all frames, and the mass-weighted mean temperature.
class FieldAverage {
 public:
  void add(const Fields& f);
  int frames() const { return frames_; }
  Fields mean() const;

 private:
  Grid grid_;
  int frames_ = 0;
  std::vector<double> solid_, envelope_solid_, mass_, px_, py_, mass_temperature_;
};

}  // namespace sipdem
