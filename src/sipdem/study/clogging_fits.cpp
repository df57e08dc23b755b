#include "sipdem/study/clogging_fits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sipdem/study/line_fit.hpp"

namespace sipdem::study {

namespace {

template <class F>
double rms_log_residual(const std::vector<SizePoint>& points, F size) {
  double ss = 0.0;
  for (const SizePoint& p : points) ss += std::pow(std::log(p.mean) - std::log(size(p.x)), 2);
  return std::sqrt(ss / static_cast<double>(points.size()));
}

}  // namespace

int spare_widths(const std::vector<SizePoint>& points, int parameters) {
  return static_cast<int>(distinct_values(points, &SizePoint::x)) - parameters;
}

double exponential_square_size(const ExponentialSquareFit& f, double x) { return f.A * std::exp(f.B * x * x); }

double power_divergence_size(const PowerDivergenceFit& f, double x) {
  return x < f.x_c ? f.C / std::pow(f.x_c - x, f.gamma) : std::numeric_limits<double>::infinity();
}

std::optional<ExponentialSquareFit> fit_exponential_square(const std::vector<SizePoint>& points) {
  if (spare_widths(points, kExponentialSquareParameters) < 0) return std::nullopt;
  std::vector<double> x2, ln_s;
  for (const SizePoint& p : points) {
    x2.push_back(p.x * p.x);
    ln_s.push_back(std::log(p.mean));
  }
  const Line l = fit_line(x2, ln_s);
  ExponentialSquareFit f{std::exp(l.intercept), l.slope, 0.0};
  f.rms_log_residual = rms_log_residual(points, [&](double x) { return exponential_square_size(f, x); });
  return f;
}

std::optional<PowerDivergenceFit> fit_power_divergence(const std::vector<SizePoint>& points, double max_gap) {
  if (spare_widths(points, kPowerDivergenceParameters) < 0) return std::nullopt;
  double x_max = -std::numeric_limits<double>::infinity();
  std::vector<double> ln_s;
  for (const SizePoint& p : points) {
    x_max = std::max(x_max, p.x);
    ln_s.push_back(std::log(p.mean));
  }
  const auto line_at = [&](double x_c) {
    std::vector<double> u;
    for (const SizePoint& p : points) u.push_back(std::log(x_c - p.x));
    return fit_line(u, ln_s);
  };
  const ScannedLine best = least_squares_scan(line_at, x_max + max_gap * 1e-6, x_max + max_gap, 1000, 4);
  PowerDivergenceFit f{std::exp(best.line.intercept), best.parameter, -best.line.slope, 0.0};
  f.rms_log_residual = rms_log_residual(points, [&](double x) { return power_divergence_size(f, x); });
  return f;
}

}  // namespace sipdem::study
