#pragma once
// Time-averaged profiles across the orifice (Janda et al., PRL 108, 248001 (2012)): the
// vertical velocity and the solid fraction in `bins` equal bins across |x| < D/2 of a
// thin horizontal band centred on the orifice plane, |y| < h/2. A host contributes to a
// bin with the exact area of its outline inside it (fields.hpp's clipping), weight
// w = M (area inside) / A. Per bin, over all samples:
//   solid fraction = mean over samples of (solid area / bin area),
//   v_y = sum w V_y / sum w   (mass weighted, as FieldAverage).
// The self-similar form of the outflow, -v_y(x) = v0 sqrt(1 - (2x/D)^2), is fitted by
// one-parameter least squares, v0 = sum(v f) / sum(f^2) with f = sqrt(1 - (2x/D)^2).
#include <cstdint>
#include <optional>
#include <vector>

#include "sipdem/world/world.hpp"

namespace sipdem {

struct OutletBand {
  double orifice = 0.0;  // D, m
  double height = 0.0;   // h, m, centred on y = 0
  int bins = 0;
};

// The running sums of the samples (kept in the run's result, so in checkpoints).
struct OutletSums {
  int samples = 0;
  std::vector<double> solid;     // per bin, sum over samples of the solid fraction
  std::vector<double> mass;      // per bin, sum of w, kg
  std::vector<double> momentum;  // per bin, sum of w V_y, kg m/s
  std::vector<int32_t> occupied; // per bin, samples in which it held solid
};

// Adds one sample of the world now.
void sample_outlet(const World& w, const OutletBand& band, OutletSums& sums);

// Adds the samples of `from` to `into` (either may hold none yet).
void add_outlet_sums(OutletSums& into, const OutletSums& from);

struct OutletBin {
  double x_over_D;        // bin centre / D, in (-1/2, 1/2)
  std::optional<double> v_y;  // m/s (negative: downward); empty if no solid was ever in it
  double solid_fraction;  // mean over all samples
  int occupied;           // samples in which the bin held solid
};

std::vector<OutletBin> outlet_profile(const OutletSums& sums, const OutletBand& band);

struct SelfSimilarFit {
  double v0;  // m/s, downward speed at the centre
  double r2;  // 1 - SS_res / SS_tot about the mean of the fitted speeds
  int bins;   // bins fitted (those with a velocity)
};

// Least squares of v = v0 sqrt(1 - (2x/D)^2) through (x_over_D[k], v[k]), |x_over_D| < 1/2;
// empty with fewer than 3 points.
std::optional<SelfSimilarFit> fit_self_similar(const std::vector<double>& x_over_D, const std::vector<double>& v);

// The fit of a profile: -v_y of the bins that have a velocity.
std::optional<SelfSimilarFit> fit_outlet_profile(const std::vector<OutletBin>& profile);

// The fitted form's shape at x/D: sqrt(1 - (2x/D)^2), 0 outside the orifice.
double self_similar_shape(double x_over_D);

}  // namespace sipdem
