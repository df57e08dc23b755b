#pragma once
// The figures of a clogging run, as SVG (svg_plot.hpp): the avalanche-size distribution
// on log-linear axes with its exponential fit (avalanche_sizes.svg), and the cumulative
// discharge against time with each clog marked (avalanche_series.svg).
#include <string>
#include <vector>

#include "sipdem/scenario/run.hpp"

namespace sipdem {

// The fraction of avalanches of size >= s against s, and exp(a - lambda s) where fitted.
std::string avalanche_sizes_svg(const std::vector<Avalanche>& avalanches);

// Particles discharged against time since opening (exit_times), with a dashed line at
// the end of each avalanche (the last exit before a clog).
std::string avalanche_series_svg(const std::vector<Avalanche>& avalanches, const std::vector<double>& exit_times);

}  // namespace sipdem
