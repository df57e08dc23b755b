#include "sipdem/io/outlet_table.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace sipdem {

std::string outlet_profile_csv(const std::vector<OutletBin>& profile, const std::optional<SelfSimilarFit>& fit) {
  std::string s = std::string(outlet_profile_header) + "\n";
  for (const OutletBin& b : profile)
    s += fmt::format("{:.6g},{},{:.6g},{},{}\n", b.x_over_D, b.v_y ? fmt::format("{:.6g}", *b.v_y) : "",
                     b.solid_fraction, b.occupied,
                     fit ? fmt::format("{:.6g}", -fit->v0 * self_similar_shape(b.x_over_D)) : "");
  return s;
}

namespace {

// The plot area in pixels and the map of (2x/D, value / top) onto it.
constexpr double left_px = 70, right_px = 570, top_px = 50, bottom_px = 330;
double px(double u) { return left_px + 0.5 * (u + 1.0) * (right_px - left_px); }
double py(double f) { return bottom_px - f * (bottom_px - top_px); }

}  // namespace

std::string outlet_profile_svg(const std::vector<OutletBin>& profile, const std::optional<SelfSimilarFit>& fit,
                               const std::string& title) {
  double v_top = fit ? fit->v0 : 0.0;
  for (const OutletBin& b : profile)
    if (b.v_y) v_top = std::max(v_top, -*b.v_y);
  v_top = v_top > 0.0 ? 1.15 * v_top : 1.0;
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"640\" height=\"390\" font-family=\"sans-serif\" "
                  "font-size=\"13\">\n<rect width=\"640\" height=\"390\" fill=\"white\"/>\n";
  s += fmt::format("<text x=\"{}\" y=\"28\">{}</text>\n", left_px, title);
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", left_px,
                   top_px, right_px - left_px, bottom_px - top_px);
  for (int k = 0; k <= 4; ++k) {
    const double u = -1.0 + 0.5 * k, f = 0.25 * k;
    s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:g}</text>\n", px(u), bottom_px + 18, u);
    s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.3g}</text>\n", left_px - 6, py(f) + 4,
                     f * v_top);
    s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" fill=\"#888\">{:g}</text>\n", right_px + 6, py(f) + 4, f);
  }
  s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">2x / D</text>\n", px(0.0), bottom_px + 40);
  s += fmt::format("<text transform=\"translate(18,{:.1f}) rotate(-90)\" text-anchor=\"middle\">-v_y (m/s)</text>\n",
                   py(0.5));
  s += fmt::format("<text transform=\"translate(628,{:.1f}) rotate(-90)\" text-anchor=\"middle\" fill=\"#888\">solid "
                   "fraction</text>\n",
                   py(0.5));
  std::string solid;
  for (const OutletBin& b : profile) solid += fmt::format("{:.1f},{:.1f} ", px(2.0 * b.x_over_D), py(b.solid_fraction));
  s += fmt::format("<polyline id=\"solid-fraction\" points=\"{}\" fill=\"none\" stroke=\"#888\" "
                   "stroke-dasharray=\"5,4\"/>\n",
                   solid);
  if (fit) {
    std::string curve;
    for (int k = 0; k <= 100; ++k) {
      const double u = -1.0 + 0.02 * k;
      curve += fmt::format("{:.1f},{:.1f} ", px(u), py(fit->v0 * self_similar_shape(0.5 * u) / v_top));
    }
    s += fmt::format("<polyline id=\"fit\" points=\"{}\" fill=\"none\" stroke=\"#c0392b\" stroke-width=\"2\"/>\n", curve);
  }
  s += "<g id=\"velocity\" fill=\"#1f4e99\">\n";
  for (const OutletBin& b : profile)
    if (b.v_y) s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\"/>\n", px(2.0 * b.x_over_D), py(-*b.v_y / v_top));
  s += "</g>\n</svg>\n";
  return s;
}

}  // namespace sipdem
