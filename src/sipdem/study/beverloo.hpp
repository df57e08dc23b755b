#pragma once
// The 2D Beverloo law (docs/validation.md, Discharge) for the flow rate per metre of depth of a
// slot of width D:  W = C rho_b sqrt(g) (D - k d)^n,  n = 3/2,
// with rho_b = phi rho the bulk density (phi = 1 - voidage) and d the grain diameter.
// (Per particle of thickness t the mass rate is W t; per particle count, W / (rho A).)
#include <optional>
#include <vector>

#include "sipdem/world/gravity.hpp"

namespace sipdem::study {

struct BeverlooPoint {
  double orifice = 0.0;       // D, m
  double flow = 0.0;          // W, kg/s per metre of depth
  double bulk_density = 0.0;  // rho_b = phi rho, kg/m^3
};

struct BeverlooFit {
  double C = 0.0, k = 0.0, n = 1.5;
  double rms_relative_error = 0.0;  // of W over the points
};

// W of the law.
double beverloo_flow(const BeverlooFit& f, double orifice, double d, double bulk_density);

// C for given k and n = 3/2 from one measured point: how far a single rate is from the law.
double beverloo_c(const BeverlooPoint& p, double d, double k);

// Least squares with n = 3/2: (W / (rho_b sqrt g))^(2/3) = C^(2/3) (D - k d) is linear in D.
// Needs two distinct widths; empty otherwise, or if the fitted slope is not positive.
std::optional<BeverlooFit> fit_beverloo(const std::vector<BeverlooPoint>& points, double d);

// n free as well: for each k on a fine grid, log W/(rho_b sqrt g) = log C + n log(D - k d) is
// linear; the k of least squared log residual wins. Needs three distinct widths.
std::optional<BeverlooFit> fit_beverloo_free_exponent(const std::vector<BeverlooPoint>& points, double d);

}  // namespace sipdem::study
