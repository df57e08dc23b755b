#include "sipdem/scenario/avalanche_stats.hpp"

#include <algorithm>
#include <cmath>

namespace sipdem {

namespace {

std::optional<ExponentialFit> fit_survival(const std::vector<int>& sizes) {
  const Survival sv = survival_function(sizes);
  const std::vector<double>& x = sv.size;
  std::vector<double> y;
  for (double f : sv.fraction) y.push_back(std::log(f));
  const size_t k = x.size();
  if (k < 3) return std::nullopt;
  double mx = 0.0, my = 0.0;
  for (size_t i = 0; i < k; ++i) mx += x[i] / k, my += y[i] / k;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (size_t i = 0; i < k; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  const double slope = sxy / sxx;
  return ExponentialFit{-slope, my - slope * mx, syy > 0.0 ? slope * sxy / syy : 1.0, static_cast<int>(k)};
}

}  // namespace

Survival survival_function(std::vector<int> sizes) {
  std::sort(sizes.begin(), sizes.end());
  const double n = static_cast<double>(sizes.size());
  Survival sv;
  for (size_t i = 0; i < sizes.size(); ++i)
    if (i == 0 || sizes[i] != sizes[i - 1]) {
      sv.size.push_back(sizes[i]);
      sv.fraction.push_back((n - static_cast<double>(i)) / n);
    }
  return sv;
}

AvalancheStats avalanche_stats(const std::vector<Avalanche>& avalanches) {
  AvalancheStats s;
  s.count = static_cast<int>(avalanches.size());
  if (avalanches.empty()) return s;
  std::vector<int> sizes;
  double total = 0.0, time = 0.0;
  for (const Avalanche& a : avalanches) {
    sizes.push_back(a.size);
    total += a.size;
    time += a.end - a.start;
  }
  const double n = s.count;
  s.mean_size = total / n;
  if (s.count >= 2) {
    double ss = 0.0;
    for (int v : sizes) ss += (v - s.mean_size) * (v - s.mean_size);
    s.size_standard_error = std::sqrt(ss / (n - 1.0) / n);
  }
  s.fit = fit_survival(sizes);
  if (time > 0.0) s.flow_rate = total / time;
  if (s.mean_size > 0.0) s.clogging_probability = 1.0 / s.mean_size;
  return s;
}

}  // namespace sipdem
