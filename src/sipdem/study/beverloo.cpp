#include "sipdem/study/beverloo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sipdem/study/line_fit.hpp"

namespace sipdem::study {

namespace {

// The law's scale-free rate W / (rho_b sqrt g), m^(3/2) for n = 3/2.
double reduced_flow(const BeverlooPoint& p) { return p.flow / (p.bulk_density * std::sqrt(standard_gravity)); }

double rms_relative_error(const BeverlooFit& f, const std::vector<BeverlooPoint>& points, double d) {
  double ss = 0.0;
  for (const BeverlooPoint& p : points) ss += std::pow(beverloo_flow(f, p.orifice, d, p.bulk_density) / p.flow - 1.0, 2);
  return std::sqrt(ss / static_cast<double>(points.size()));
}

}  // namespace

double beverloo_flow(const BeverlooFit& f, double orifice, double d, double bulk_density) {
  const double opening = orifice - f.k * d;
  return opening > 0.0 ? f.C * bulk_density * std::sqrt(standard_gravity) * std::pow(opening, f.n) : 0.0;
}

double beverloo_c(const BeverlooPoint& p, double d, double k) { return reduced_flow(p) / std::pow(p.orifice - k * d, 1.5); }

std::optional<BeverlooFit> fit_beverloo(const std::vector<BeverlooPoint>& points, double d) {
  if (distinct_values(points, &BeverlooPoint::orifice) < 2) return std::nullopt;
  std::vector<double> x, y;
  for (const BeverlooPoint& p : points) {
    x.push_back(p.orifice);
    y.push_back(std::pow(reduced_flow(p), 2.0 / 3.0));
  }
  const Line l = fit_line(x, y);
  if (!(l.slope > 0.0)) return std::nullopt;
  BeverlooFit f;
  f.C = std::pow(l.slope, 1.5);
  f.k = -l.intercept / (l.slope * d);
  f.rms_relative_error = rms_relative_error(f, points, d);
  return f;
}

std::optional<BeverlooFit> fit_beverloo_free_exponent(const std::vector<BeverlooPoint>& points, double d) {
  if (distinct_values(points, &BeverlooPoint::orifice) < 3) return std::nullopt;
  double d_min = std::numeric_limits<double>::infinity();
  std::vector<double> log_w;
  for (const BeverlooPoint& p : points) {
    d_min = std::min(d_min, p.orifice);
    log_w.push_back(std::log(reduced_flow(p)));
  }
  // k from -5 (an opening wider than the slot: the law's usual k is 1-2) up to just below
  // the smallest D/d, where the narrowest opening closes.
  const auto line_at = [&](double k) {
    std::vector<double> x;
    for (const BeverlooPoint& p : points) x.push_back(std::log(p.orifice - k * d));
    return fit_line(x, log_w);
  };
  const ScannedLine best = least_squares_scan(line_at, -5.0, d_min / d - 1e-6, 2000, 2);
  BeverlooFit f;
  f.C = std::exp(best.line.intercept);
  f.k = best.parameter;
  f.n = best.line.slope;
  f.rms_relative_error = rms_relative_error(f, points, d);
  return f;
}

}  // namespace sipdem::study
