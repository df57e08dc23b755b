#pragma once
// The paper's grain (its Table 1, docs/validation.md's reference hopper), for the physics tests: each closed
// form is checked on the particle the study itself uses, spelt out once.
#include "sipdem/geometry/polygon.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem::grain {

inline constexpr double kArea = 6.5e-6;         // m^2, every particle's A_p
inline constexpr double kDensity = 2500.0;      // kg/m^3
inline constexpr double kThickness = 2.877e-3;  // m, out of plane: M = rho A t
inline constexpr double kDs = 3.6e-4;           // m, d_s = d_eq / 8
inline constexpr double kK = 2500.0;            // N/m, a contact stiffness k_n = k_t

// A host of this grain, its border decorated with sub-spheres of diameter d_s.
inline HostShape host_shape(ShapeDef shape) {
  return make_host_shape(shape, kDs, Placement::on_border, kDensity, kThickness);
}

}  // namespace sipdem::grain
