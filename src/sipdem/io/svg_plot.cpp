#include "sipdem/io/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace sipdem {

namespace {

constexpr double width = 640, height = 420, left = 72, right = 24, top = 40, bottom = 56;

std::string escaped(const std::string& s) {
  std::string out;
  for (char ch : s) out += ch == '&' ? "&amp;" : ch == '<' ? "&lt;" : ch == '>' ? "&gt;" : std::string(1, ch);
  return out;
}

// Ticks at 1, 2 or 5 times a power of ten, about five across [lo, hi].
std::vector<double> linear_ticks(double lo, double hi) {
  const double raw = (hi - lo) / 5.0, power = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / power < 1.5 ? power : raw / power < 3.5 ? 2.0 * power : raw / power < 7.5 ? 5.0 * power
                                                                                                       : 10.0 * power;
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  // an empty or degenerate range widened to a unit one
  void settle() {
    if (lo > hi) lo = 0.0, hi = 1.0;
    if (lo == hi) lo -= 0.5, hi += 0.5;
  }
};

}  // namespace

std::string svg_plot(const Plot& p) {
  const auto ty = [&](double y) { return p.log_y ? std::log10(y) : y; };
  Range xr, yr;
  for (const PlotSeries& s : p.series)
    for (size_t k = 0; k < s.x.size(); ++k)
      if (!p.log_y || s.y[k] > 0.0) xr.add(s.x[k]), yr.add(ty(s.y[k]));
  for (double m : p.x_marks) xr.add(m);
  xr.settle();
  if (p.log_y) yr.lo = std::floor(yr.lo), yr.hi = std::ceil(yr.hi);
  yr.settle();
  const double pw = width - left - right, ph = height - top - bottom;
  const auto X = [&](double x) { return left + (x - xr.lo) / (xr.hi - xr.lo) * pw; };
  const auto Y = [&](double y) { return top + ph - (y - yr.lo) / (yr.hi - yr.lo) * ph; };

  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width, height);
  s += fmt::format("<text x=\"{}\" y=\"24\" text-anchor=\"middle\" font-size=\"14\">{}</text>\n", left + 0.5 * pw,
                   escaped(p.title));
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", left, top,
                   pw, ph);
  for (double v : linear_ticks(xr.lo, xr.hi))
    s += fmt::format("<line x1=\"{0:.2f}\" y1=\"{1}\" x2=\"{0:.2f}\" y2=\"{2}\" stroke=\"black\"/>"
                     "<text x=\"{0:.2f}\" y=\"{3}\" text-anchor=\"middle\">{4:g}</text>\n",
                     X(v), top + ph, top + ph + 5, top + ph + 18, v);
  std::vector<double> yt;
  if (p.log_y)
    for (double e = yr.lo; e <= yr.hi + 1e-9; e += 1.0) yt.push_back(e);
  else
    yt = linear_ticks(yr.lo, yr.hi);
  for (double v : yt)
    s += fmt::format("<line x1=\"{0}\" y1=\"{1:.2f}\" x2=\"{2}\" y2=\"{1:.2f}\" stroke=\"black\"/>"
                     "<text x=\"{3}\" y=\"{4:.2f}\" text-anchor=\"end\">{5}</text>\n",
                     left - 5, Y(v), left, left - 8, Y(v) + 4, p.log_y ? fmt::format("1e{:g}", v) : fmt::format("{:g}", v));
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", left + 0.5 * pw, height - 14,
                   escaped(p.x_label));
  s += fmt::format("<text transform=\"translate(18,{}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n", top + 0.5 * ph,
                   escaped(p.y_label));
  s += "<g id=\"marks\">\n";
  for (double m : p.x_marks)
    s += fmt::format("<line x1=\"{0:.2f}\" y1=\"{1}\" x2=\"{0:.2f}\" y2=\"{2}\" stroke=\"#d62728\" "
                     "stroke-dasharray=\"4 3\" stroke-width=\"0.8\"/>\n",
                     X(m), top, top + ph);
  s += "</g>\n";
  for (const PlotSeries& sr : p.series) {
    s += fmt::format("<g id=\"{}\">\n", escaped(sr.id));
    std::string pts;
    for (size_t k = 0; k < sr.x.size(); ++k) {
      if (p.log_y && sr.y[k] <= 0.0) continue;
      const double px = X(sr.x[k]), py = Y(ty(sr.y[k]));
      if (sr.style == PlotStyle::points)
        s += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3\" fill=\"{}\"/>\n", px, py, sr.colour);
      else
        pts += fmt::format("{:.2f},{:.2f} ", px, py);
    }
    if (!pts.empty())
      s += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>\n", pts, sr.colour);
    s += "</g>\n";
  }
  double ly = top + 16;
  const double lx = p.legend_left ? left + 12 : left + pw - 190;
  const auto legend = [&](const std::string& label, const std::string& colour, bool dashed) {
    s += fmt::format("<line x1=\"{0}\" y1=\"{1:.1f}\" x2=\"{2}\" y2=\"{1:.1f}\" stroke=\"{3}\" stroke-width=\"2\"{4}/>"
                     "<text x=\"{5}\" y=\"{6:.1f}\">{7}</text>\n",
                     lx, ly, lx + 20, colour, dashed ? " stroke-dasharray=\"4 3\"" : "", lx + 26, ly + 4,
                     escaped(label));
    ly += 16;
  };
  for (const PlotSeries& sr : p.series) legend(sr.label, sr.colour, false);
  if (!p.x_marks.empty()) legend(p.marks_label, "#d62728", true);
  s += "</svg>\n";
  return s;
}

}  // namespace sipdem
