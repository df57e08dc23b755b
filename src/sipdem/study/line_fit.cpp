#include "sipdem/study/line_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sipdem::study {

Line fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0.0, sy = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
  }
  const double mx = sx / n, my = sy / n;
  double sxx = 0.0, sxy = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  Line l;
  l.slope = sxy / sxx;
  l.intercept = my - l.slope * mx;
  for (size_t i = 0; i < x.size(); ++i) l.sse += std::pow(y[i] - (l.slope * x[i] + l.intercept), 2);
  return l;
}

ScannedLine least_squares_scan(const std::function<Line(double)>& line_at, double lo, double hi, int grid, int passes) {
  ScannedLine best{lo, {}};
  for (int pass = 0; pass < passes; ++pass) {
    double best_sse = std::numeric_limits<double>::infinity();
    const double step = (hi - lo) / grid;
    for (int i = 0; i <= grid; ++i) {
      const double p = lo + step * i;
      if (const Line l = line_at(p); l.sse < best_sse) {
        best_sse = l.sse;
        best = {p, l};
      }
    }
    lo = std::max(lo, best.parameter - step);
    hi = std::min(hi, best.parameter + step);
  }
  return best;
}

}  // namespace sipdem::study
