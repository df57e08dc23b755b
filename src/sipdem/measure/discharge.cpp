#include "sipdem/measure/discharge.hpp"

#include <cmath>

namespace sipdem {

std::optional<FlowRateFit> fit_flow_rate(const std::vector<double>& t, int total, double lo, double hi) {
  double st = 0, sn = 0, stt = 0, stn = 0;
  int k = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    const double count = static_cast<double>(i + 1);
    const double f = count / total;
    if (f < lo || f > hi) continue;
    st += t[i];
    sn += count;
    stt += t[i] * t[i];
    stn += t[i] * count;
    ++k;
  }
  if (k < 3) return std::nullopt;
  const double denom = k * stt - st * st;
  if (denom <= 0.0) return std::nullopt;
  FlowRateFit fit;
  fit.particles_per_second = (k * stn - st * sn) / denom;
  fit.intercept = (sn - fit.particles_per_second * st) / k;
  fit.points = k;
  return fit;
}

std::vector<double> species_flow_rates(const std::vector<double>& t, const std::vector<int32_t>& species, size_t n,
                                       int total, double lo, double hi) {
  double st = 0, stt = 0;
  std::vector<double> sn(n, 0.0), stn(n, 0.0), count(n, 0.0);
  int k = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    count[static_cast<size_t>(species[i])] += 1.0;
    const double f = static_cast<double>(i + 1) / total;
    if (f < lo || f > hi) continue;
    st += t[i];
    stt += t[i] * t[i];
    for (size_t s = 0; s < n; ++s) {
      sn[s] += count[s];
      stn[s] += t[i] * count[s];
    }
    ++k;
  }
  const double denom = k * stt - st * st;
  if (k < 3 || denom <= 0.0) return {};
  std::vector<double> rate(n);
  for (size_t s = 0; s < n; ++s) rate[s] = (k * stn[s] - st * sn[s]) / denom;
  return rate;
}

std::optional<double> time_to_fraction(const std::vector<double>& t, int total, double f) {
  const size_t needed = static_cast<size_t>(std::ceil(f * total - 1e-9));
  if (needed == 0) return 0.0;
  if (t.size() < needed) return std::nullopt;
  return t[needed - 1];
}

}  // namespace sipdem
