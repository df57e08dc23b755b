#pragma once
// The residual heap of a flat-bottomed silo: what stays on the floor beside the orifice
// once the discharge has stopped rests at the angle of repose (Nedderman, Statics and
// Kinematics of Granular Materials, 1992). The free surface is the highest outline point of the
// hosts whose centroid lies in each column of width d_eq across the bin; on each side of
// the orifice a least-squares line through the column tops between the orifice edge
// plus heap_orifice_margin d_eq and the wall less heap_wall_margin d_eq gives the angle.
#include <optional>
#include <vector>

#include "sipdem/world/world.hpp"

namespace sipdem {

inline constexpr double heap_orifice_margin = 2.0;  // d_eq left out beside the orifice edge
inline constexpr double heap_wall_margin = 2.0;     // d_eq left out beside the side wall

struct SurfaceColumn {
  double x;    // column centre, m
  double top;  // highest outline point of its hosts, m
};

// The columns of width about `column` (the bin's width split evenly) across |x| < W/2
// that hold the centroid of a host above y_floor.
std::vector<SurfaceColumn> free_surface(const World& w, double width, double column, double y_floor);

struct LineFit {
  double slope, intercept;
  double r2;   // of the straight line (1 if the tops do not vary)
  int points;
};

// Ordinary least squares y = slope x + intercept; empty with fewer than 3 points or one x.
std::optional<LineFit> fit_line(const std::vector<double>& x, const std::vector<double>& y);

struct HeapSide {
  double angle_deg;  // of the surface rising from the orifice towards the wall
  LineFit fit;
};

struct ResidualHeap {
  std::optional<HeapSide> left, right;  // empty where fewer than 3 columns lie in range
};

// The heap of a silo of width W and orifice D, hosts above the floor y = 0.
ResidualHeap residual_heap(const World& w, double width, double orifice, double d_eq);

}  // namespace sipdem
