#pragma once
// Bulk measures of the bed: kinetic energy, rms speed, and the global voidage.
#include "sipdem/world/world.hpp"

namespace sipdem {

struct BedState {
  double kinetic_energy = 0.0;  // translational + rotational of the hosts in the bed, J
  double rms_speed = 0.0;       // sqrt(2 KE / sum M), m/s
  int hosts = 0;                // hosts counted (centroid above y_floor)
  double surface = 0.0;         // free-surface height, m
};

// Hosts whose centroid is above y_floor form the bed. The free surface is the 98th
// percentile of their centroid heights plus the mean reach: robust to a few grains
// thrown above the surface, and within about one grain layer of the true surface.
BedState bed_state(const Hosts& h, double y_floor);

}  // namespace sipdem
