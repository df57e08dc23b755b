#include "sipdem/measure/heap.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sipdem/measure/outline.hpp"

namespace sipdem {

std::vector<SurfaceColumn> free_surface(const World& w, double width, double column, double y_floor) {
  const int n = std::max(1, static_cast<int>(std::round(width / column)));
  const double cw = width / n;
  std::vector<double> top(static_cast<size_t>(n), -INFINITY);
  const auto body = shape_outlines(w);
  std::vector<Vec2> outline;
  for (size_t i = 0; i < w.hosts.size(); ++i) {
    if (w.hosts.y[i] < y_floor) continue;
    const int k = static_cast<int>(std::floor((w.hosts.x[i] + 0.5 * width) / cw));
    if (k < 0 || k >= n) continue;
    outline.clear();
    host_outline(w, body, i, outline);
    for (Vec2 v : outline) top[static_cast<size_t>(k)] = std::max(top[static_cast<size_t>(k)], v.y);
  }
  std::vector<SurfaceColumn> out;
  for (int k = 0; k < n; ++k)
    if (std::isfinite(top[static_cast<size_t>(k)])) out.push_back({-0.5 * width + (k + 0.5) * cw, top[static_cast<size_t>(k)]});
  return out;
}

std::optional<LineFit> fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  if (n < 3) return std::nullopt;
  double mx = 0.0, my = 0.0;
  for (size_t i = 0; i < n; ++i) mx += x[i] / static_cast<double>(n), my += y[i] / static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0.0) return std::nullopt;
  const double slope = sxy / sxx;
  return LineFit{slope, my - slope * mx, syy > 0.0 ? slope * sxy / syy : 1.0, static_cast<int>(n)};
}

ResidualHeap residual_heap(const World& w, double width, double orifice, double d_eq) {
  const double inner = 0.5 * orifice + heap_orifice_margin * d_eq, outer = 0.5 * width - heap_wall_margin * d_eq;
  std::vector<double> xl, yl, xr, yr;
  for (const SurfaceColumn& c : free_surface(w, width, d_eq, 0.0)) {
    const double a = std::abs(c.x);
    if (a < inner || a > outer) continue;
    (c.x < 0.0 ? xl : xr).push_back(c.x);
    (c.x < 0.0 ? yl : yr).push_back(c.top);
  }
  // The left side rises towards -x: its angle is that of the negated slope.
  auto side = [](std::optional<LineFit> f, double sign) -> std::optional<HeapSide> {
    if (!f) return std::nullopt;
    return HeapSide{std::atan(sign * f->slope) * 180.0 / std::numbers::pi, *f};
  };
  return {side(fit_line(xl, yl), -1.0), side(fit_line(xr, yr), 1.0)};
}

}  // namespace sipdem
