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

// How many distinct values of `value(item)` the items hold (a fit needs as many as it has
// parameters), e.g. distinct_values(points, &Point::x).
template <class T, class F>
size_t distinct_values(const std::vector<T>& items, F value) {
  std::set<double> seen;
  for (const T& item : items) seen.insert(std::invoke(value, item));
  return seen.size();
}

}  // namespace sipdem::study
