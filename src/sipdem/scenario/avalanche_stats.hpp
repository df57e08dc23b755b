#pragma once
// Statistics of the avalanches of a clogging run (docs/model.md): the mean size with its
// standard error, the exponential fit of the size distribution, the flow rate during
// avalanches and the clogging probability per particle.
#include <optional>
#include <vector>

#include "sipdem/scenario/run.hpp"

namespace sipdem {

// ln S(s) = a - lambda s fitted by least squares to the survival function S(s), the
// fraction of avalanches of size >= s, at each distinct size: an exponential size
// distribution is a straight line of slope -lambda.
struct ExponentialFit {
  double decay_constant;  // lambda, 1/particles
  double intercept;       // a
  double r2;              // of the straight line
  int points;             // distinct sizes
};

// The survival function at each distinct size, ascending: S(s) = fraction of sizes >= s.
struct Survival {
  std::vector<double> size, fraction;
};
Survival survival_function(std::vector<int> sizes);

struct AvalancheStats {
  int count = 0;
  double mean_size = 0.0;                      // <s>, particles
  std::optional<double> size_standard_error;   // sd / sqrt(n), n >= 2
  std::optional<ExponentialFit> fit;           // at least 3 distinct sizes
  std::optional<double> flow_rate;             // particles/s: sum of sizes / sum of durations
  std::optional<double> clogging_probability;  // per particle passing the orifice, 1 / <s>
};

AvalancheStats avalanche_stats(const std::vector<Avalanche>& avalanches);

}  // namespace sipdem
