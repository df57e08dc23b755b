#pragma once
// Measures of a mixture (several species, HostShape::species): counts per species and
// the Lacey mixing index of the bed (docs/case-file.md, [[species]]).
#include <cstdint>
#include <vector>

#include "sipdem/measure/outline.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

// Square cells of the Lacey index: this many of the largest d_eq on a side.
inline constexpr double mixing_cell_diameters = 4.0;

// How many of `species` (0 .. n-1) there are of each.
std::vector<int> species_counts(const std::vector<int32_t>& species, size_t n);

// The Lacey index M = (S0^2 - S^2) / (S0^2 - SR^2) of species 0 against the rest, over the
// hosts whose centroid is at y >= 0, binned in square cells of side `cell` (corners on
// multiples of it): S^2 the particle-weighted variance of the cells' species-0 fraction
// about the bed's p, S0^2 = p (1 - p) (fully segregated), SR^2 = S0^2 / n (a random
// mixture, n the mean particles per occupied cell). 0 segregated, 1 randomly mixed; NaN
// where p is 0 or 1 or n <= 1.
double lacey_index(const World& w, double cell);

// The solid area of the hosts whose centroid is at y >= y_floor, each with its shape's
// nominal area A or its cover's envelope area A_env.
double bed_area(const World& w, double y_floor, AreaBasis basis);

}  // namespace sipdem
