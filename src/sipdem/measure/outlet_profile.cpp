#include "sipdem/measure/outlet_profile.hpp"

#include <algorithm>
#include <cmath>

#include "sipdem/measure/fields.hpp"
#include "sipdem/measure/outline.hpp"

namespace sipdem {

void sample_outlet(const World& w, const OutletBand& band, OutletSums& sums) {
  const size_t n = static_cast<size_t>(band.bins);
  if (sums.solid.size() != n) {
    sums.solid.assign(n, 0.0);
    sums.mass.assign(n, 0.0);
    sums.momentum.assign(n, 0.0);
    sums.occupied.assign(n, 0);
  }
  const Hosts& h = w.hosts;
  const auto body = shape_outlines(w);
  const std::vector<double> extent = outline_extents(body);
  const double half = 0.5 * band.orifice, top = 0.5 * band.height, bin = band.orifice / band.bins;
  std::vector<double> area(n, 0.0);
  std::vector<Vec2> outline;
  for (size_t i = 0; i < h.size(); ++i) {
    const double r = std::max(h.reach[i], extent[static_cast<size_t>(h.shape[i])]);
    if (std::abs(h.y[i]) > top + r || std::abs(h.x[i]) > half + r) continue;
    outline.clear();
    host_outline(w, body, i, outline);
    const double per_area = h.mass[i] / w.shapes[static_cast<size_t>(h.shape[i])].shape.area;
    const int k0 = std::max(0, static_cast<int>(std::floor((h.x[i] - r + half) / bin)));
    const int k1 = std::min(band.bins - 1, static_cast<int>(std::floor((h.x[i] + r + half) / bin)));
    for (int k = k0; k <= k1; ++k) {
      const double a = clipped_area(outline, {-half + k * bin, -top}, {-half + (k + 1) * bin, top});
      if (a <= 0.0) continue;
      const size_t kk = static_cast<size_t>(k);
      area[kk] += a;
      sums.mass[kk] += per_area * a;
      sums.momentum[kk] += per_area * a * h.vy[i];
    }
  }
  for (size_t k = 0; k < n; ++k) {
    sums.solid[k] += area[k] / (bin * band.height);
    if (area[k] > 0.0) ++sums.occupied[k];
  }
  ++sums.samples;
}

void add_outlet_sums(OutletSums& into, const OutletSums& from) {
  if (from.samples == 0) return;
  if (into.samples == 0) {
    into = from;
    return;
  }
  for (size_t k = 0; k < into.solid.size(); ++k) {
    into.solid[k] += from.solid[k];
    into.mass[k] += from.mass[k];
    into.momentum[k] += from.momentum[k];
    into.occupied[k] += from.occupied[k];
  }
  into.samples += from.samples;
}

std::vector<OutletBin> outlet_profile(const OutletSums& sums, const OutletBand& band) {
  std::vector<OutletBin> out;
  for (int k = 0; k < band.bins; ++k) {
    const size_t kk = static_cast<size_t>(k);
    OutletBin b{(k + 0.5) / band.bins - 0.5, std::nullopt, 0.0, 0};
    if (sums.samples > 0 && kk < sums.solid.size()) {
      b.solid_fraction = sums.solid[kk] / sums.samples;
      b.occupied = sums.occupied[kk];
      if (sums.mass[kk] > 0.0) b.v_y = sums.momentum[kk] / sums.mass[kk];
    }
    out.push_back(b);
  }
  return out;
}

double self_similar_shape(double x_over_D) {
  const double u = 2.0 * x_over_D;
  return std::abs(u) < 1.0 ? std::sqrt(1.0 - u * u) : 0.0;
}

std::optional<SelfSimilarFit> fit_self_similar(const std::vector<double>& x_over_D, const std::vector<double>& v) {
  const size_t n = x_over_D.size();
  if (n < 3) return std::nullopt;
  double vf = 0.0, ff = 0.0, mean = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double f = self_similar_shape(x_over_D[k]);
    vf += v[k] * f;
    ff += f * f;
    mean += v[k] / static_cast<double>(n);
  }
  if (ff <= 0.0) return std::nullopt;
  const double v0 = vf / ff;
  double ss_res = 0.0, ss_tot = 0.0;
  for (size_t k = 0; k < n; ++k) {
    ss_res += std::pow(v[k] - v0 * self_similar_shape(x_over_D[k]), 2);
    ss_tot += std::pow(v[k] - mean, 2);
  }
  const double r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : (ss_res == 0.0 ? 1.0 : 0.0);
  return SelfSimilarFit{v0, r2, static_cast<int>(n)};
}

std::optional<SelfSimilarFit> fit_outlet_profile(const std::vector<OutletBin>& profile) {
  std::vector<double> x, v;
  for (const OutletBin& b : profile)
    if (b.v_y) x.push_back(b.x_over_D), v.push_back(-*b.v_y);
  return fit_self_similar(x, v);
}

}  // namespace sipdem
