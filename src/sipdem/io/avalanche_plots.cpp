#include "sipdem/io/avalanche_plots.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "sipdem/io/svg_plot.hpp"
#include "sipdem/scenario/avalanche_stats.hpp"

namespace sipdem {

namespace {

// Cumulative-discharge points drawn at most: every k-th exit beyond that.
constexpr size_t max_series_points = 4000;

}  // namespace

std::string avalanche_sizes_svg(const std::vector<Avalanche>& avalanches) {
  std::vector<int> sizes;
  for (const Avalanche& a : avalanches) sizes.push_back(a.size);
  const Survival sv = survival_function(sizes);
  Plot p{fmt::format("Avalanche sizes ({} avalanches)", avalanches.size()), "avalanche size s (particles)",
         "fraction of avalanches of size >= s", true, {}, {}, "", false};
  p.series.push_back({"series-survival", "measured", sv.size, sv.fraction, PlotStyle::points, "#1f77b4"});
  if (const auto fit = avalanche_stats(avalanches).fit) {
    PlotSeries line{"series-fit",
                    fmt::format("exp({:.3g} - {:.3g} s), R2 = {:.3f}", fit->intercept, fit->decay_constant, fit->r2),
                    {},
                    {},
                    PlotStyle::line,
                    "#ff7f0e"};
    const double lo = sv.size.front(), hi = sv.size.back();
    for (int k = 0; k <= 50; ++k) {  // drawn where it is a fraction, <= 1
      const double s = lo + (hi - lo) * k / 50.0, f = std::exp(fit->intercept - fit->decay_constant * s);
      if (f > 1.0) continue;
      line.x.push_back(s);
      line.y.push_back(f);
    }
    p.series.push_back(line);
  }
  return svg_plot(p);
}

std::string avalanche_series_svg(const std::vector<Avalanche>& avalanches, const std::vector<double>& exit_times) {
  PlotSeries curve{"series-discharged", "discharged", {0.0}, {0.0}, PlotStyle::line, "#1f77b4"};
  const size_t stride = std::max<size_t>(1, (exit_times.size() + max_series_points - 1) / max_series_points);
  for (size_t k = 0; k < exit_times.size(); ++k)
    if (k % stride == 0 || k + 1 == exit_times.size()) {
      curve.x.push_back(exit_times[k]);
      curve.y.push_back(static_cast<double>(k + 1));
    }
  Plot p{fmt::format("Discharge in avalanches ({} clogs)", avalanches.size()), "time since opening (s)",
         "particles discharged", false, {curve}, {}, "clog", true};
  for (const Avalanche& a : avalanches) p.x_marks.push_back(a.end);
  return svg_plot(p);
}

}  // namespace sipdem
