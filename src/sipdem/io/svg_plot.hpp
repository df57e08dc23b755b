#pragma once
// A small SVG line and scatter plot for the figures a run writes (no plotting library):
// linear x, linear or logarithmic y, labelled ticks, a legend, and vertical marks. Each
// series is a group whose id names it, so a reader or a test can find it.
#include <cstddef>
#include <string>
#include <vector>

namespace sipdem {

enum class PlotStyle { line, points };

struct PlotSeries {
  std::string id;      // SVG group id, "series-..." by convention
  std::string label;   // legend entry
  std::vector<double> x, y;
  PlotStyle style = PlotStyle::line;
  std::string colour = "#1f77b4";
};

struct Plot {
  std::string title, x_label, y_label;
  bool log_y = false;             // base 10; points with y <= 0 are left out
  std::vector<PlotSeries> series;
  std::vector<double> x_marks;    // dashed vertical lines across the plot
  std::string marks_label;        // their legend entry
  bool legend_left = false;       // the legend in the top-left corner (else top-right)
};

// Colours for series drawn side by side, cycled.
inline const std::string& series_colour(size_t k) {
  static const std::vector<std::string> colours{"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                                "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  return colours[k % colours.size()];
}

// The whole SVG document.
std::string svg_plot(const Plot& p);

}  // namespace sipdem
