#pragma once
// Ordinary least squares of a straight line, shared by the studies' fits.
#include <cstddef>
#include <vector>

namespace sipdem::study {

struct Line {
  double slope = 0.0, intercept = 0.0, sse = 0.0;  // sse: sum of squared residuals
};

// y = slope x + intercept; x must hold two distinct values.
Line fit_line(const std::vector<double>& x, const std::vector<double>& y);

// How many distinct values x holds: a fit needs as many as it has parameters.
size_t distinct_values(const std::vector<double>& x);

}  // namespace sipdem::study
