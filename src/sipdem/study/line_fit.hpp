#pragma once
// Ordinary least squares of a straight line, shared by the studies' fits.
#include <cstddef>
#include <functional>
#include <set>
#include <vector>

namespace sipdem::study {

struct Line {
  double slope = 0.0, intercept = 0.0, sse = 0.0;  // sse: sum of squared residuals
};

// y = slope x + intercept; x must hold two distinct values.
Line fit_line(const std::vector<double>& x, const std::vector<double>& y);

// The line fit line_at(p) of least sse over p in [lo, hi], and that p.
struct ScannedLine {
  double parameter = 0.0;
  Line line;
};

// Nested grid scans for the p of least sse: each of `passes` passes tries grid + 1 evenly
// spaced p (the first of equal sse wins) and narrows [lo, hi] to the two cells around the
// best. The residual of a fit with a parameter inside a logarithm can have shallow local
// minima, so no bracketing method is trusted on its own.
ScannedLine least_squares_scan(const std::function<Line(double)>& line_at, double lo, double hi, int grid, int passes);

// How many distinct values of `value(item)` the items hold (a fit needs as many as it has
// parameters), e.g. distinct_values(points, &Point::x).
template <class T, class F>
size_t distinct_values(const std::vector<T>& items, F value) {
  std::set<double> seen;
  for (const T& item : items) seen.insert(std::invoke(value, item));
  return seen.size();
}

}  // namespace sipdem::study
