#include "sipdem/io/outlet_table.hpp"

#include <fmt/format.h>

#include "sipdem/io/svg_plot.hpp"

namespace sipdem {

std::string outlet_profile_csv(const std::vector<OutletBin>& profile, const std::optional<SelfSimilarFit>& fit) {
  std::string s = std::string(outlet_profile_header) + "\n";
  for (const OutletBin& b : profile)
    s += fmt::format("{:.6g},{},{:.6g},{},{}\n", b.x_over_D, b.v_y ? fmt::format("{:.6g}", *b.v_y) : "",
                     b.solid_fraction, b.occupied,
                     fit ? fmt::format("{:.6g}", -fit->v0 * self_similar_shape(b.x_over_D)) : "");
  return s;
}

// -v_y and the solid fraction share one axis: outlet speeds of granular flows are of order
// sqrt(g D), below a few m/s, and the fraction lies in [0, 1].
std::string outlet_profile_svg(const std::vector<OutletBin>& profile, const std::optional<SelfSimilarFit>& fit,
                               const std::string& title) {
  Plot p{title, "2x / D", "-v_y (m/s), solid fraction", false, {}, {}, "", false};
  PlotSeries speed{"series-velocity", "-v_y", {}, {}, PlotStyle::points, "#1f4e99"};
  PlotSeries solid{"series-solid-fraction", "solid fraction", {}, {}, PlotStyle::line, "#888888"};
  for (const OutletBin& b : profile) {
    if (b.v_y) speed.x.push_back(2.0 * b.x_over_D), speed.y.push_back(-*b.v_y);
    solid.x.push_back(2.0 * b.x_over_D), solid.y.push_back(b.solid_fraction);
  }
  p.series = {speed, solid};
  if (fit) {
    PlotSeries curve{"series-fit", fmt::format("v0 sqrt(1 - (2x/D)^2), v0 = {:.3g} m/s", fit->v0), {}, {},
                     PlotStyle::line, "#c0392b"};
    for (int k = 0; k <= 100; ++k) {
      const double u = -1.0 + 0.02 * k;
      curve.x.push_back(u), curve.y.push_back(fit->v0 * self_similar_shape(0.5 * u));
    }
    p.series.push_back(curve);
  }
  return svg_plot(p);
}

}  // namespace sipdem
