#include "sipdem/measure/fields.hpp"

#include <algorithm>
#include <cmath>

#include "sipdem/measure/outline.hpp"

namespace sipdem {

namespace {

// Cells below the orifice plane: the exit line lies 5 d_eq = 2.5 cells down.
constexpr int cells_below_orifice = 3;

// Keeps the part of `in` on the side of the axis-aligned line where inside(p) holds
// (one Sutherland-Hodgman pass); `cut` gives the crossing point of an edge.
template <class Inside, class Cut>
void clip_pass(const std::vector<Vec2>& in, std::vector<Vec2>& out, Inside inside, Cut cut) {
  out.clear();
  const size_t n = in.size();
  for (size_t k = 0; k < n; ++k) {
    const Vec2 a = in[k], b = in[(k + 1) % n];
    const bool ia = inside(a), ib = inside(b);
    if (ia) out.push_back(a);
    if (ia != ib) out.push_back(cut(a, b));
  }
}

double shoelace(const std::vector<Vec2>& p) {
  double s = 0.0;
  for (size_t k = 0; k < p.size(); ++k) s += cross(p[k], p[(k + 1) % p.size()]);
  return 0.5 * s;
}

// Area of `polygon` inside [lo, hi], using two scratch buffers.
double clipped_area(const std::vector<Vec2>& polygon, Vec2 lo, Vec2 hi, std::vector<Vec2>& a, std::vector<Vec2>& b) {
  auto at_x = [](Vec2 p, Vec2 q, double x) { return Vec2{x, p.y + (q.y - p.y) * (x - p.x) / (q.x - p.x)}; };
  auto at_y = [](Vec2 p, Vec2 q, double y) { return Vec2{p.x + (q.x - p.x) * (y - p.y) / (q.y - p.y), y}; };
  clip_pass(polygon, a, [&](Vec2 p) { return p.x >= lo.x; }, [&](Vec2 p, Vec2 q) { return at_x(p, q, lo.x); });
  clip_pass(a, b, [&](Vec2 p) { return p.x <= hi.x; }, [&](Vec2 p, Vec2 q) { return at_x(p, q, hi.x); });
  clip_pass(b, a, [&](Vec2 p) { return p.y >= lo.y; }, [&](Vec2 p, Vec2 q) { return at_y(p, q, lo.y); });
  clip_pass(a, b, [&](Vec2 p) { return p.y <= hi.y; }, [&](Vec2 p, Vec2 q) { return at_y(p, q, hi.y); });
  return b.size() < 3 ? 0.0 : std::abs(shoelace(b));
}

// One host's share of one cell.
struct Share {
  size_t cell, host;
  double weight;  // w_ic, kg
  double area;    // m^2
};

// Calls f(cell, area) for every cell of the grid that the outline overlaps.
template <class F>
void for_each_overlap(const std::vector<Vec2>& outline, const Grid& g, std::vector<Vec2>& a, std::vector<Vec2>& b,
                      F f) {
  double x0 = outline[0].x, x1 = x0, y0 = outline[0].y, y1 = y0;
  for (Vec2 v : outline) {
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x);
    y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  }
  const int ix0 = std::max(0, static_cast<int>(std::floor((x0 - g.origin.x) / g.cell)));
  const int ix1 = std::min(g.nx - 1, static_cast<int>(std::floor((x1 - g.origin.x) / g.cell)));
  const int iy0 = std::max(0, static_cast<int>(std::floor((y0 - g.origin.y) / g.cell)));
  const int iy1 = std::min(g.ny - 1, static_cast<int>(std::floor((y1 - g.origin.y) / g.cell)));
  for (int iy = iy0; iy <= iy1; ++iy)
    for (int ix = ix0; ix <= ix1; ++ix) {
      const Vec2 lo = g.origin + Vec2{ix * g.cell, iy * g.cell};
      const double area = clipped_area(outline, lo, lo + Vec2{g.cell, g.cell}, a, b);
      if (area > 0.0) f(static_cast<size_t>(iy) * static_cast<size_t>(g.nx) + static_cast<size_t>(ix), area);
    }
}

}  // namespace

Grid hopper_field_grid(double width, double height, double d_eq) {
  Grid g;
  g.cell = field_cell_diameters * d_eq;
  const int half = static_cast<int>(std::ceil(0.5 * width / g.cell));
  g.nx = 2 * half;
  g.ny = static_cast<int>(std::ceil(height / g.cell)) + cells_below_orifice;
  g.origin = {-half * g.cell, -cells_below_orifice * g.cell};
  return g;
}

double clipped_area(const std::vector<Vec2>& polygon, Vec2 lo, Vec2 hi) {
  thread_local std::vector<Vec2> a, b;  // kept: the outlet profile clips hosts at every step
  return clipped_area(polygon, lo, hi, a, b);
}

Fields coarse_grain(const World& w, const std::vector<size_t>& hosts, const Grid& grid) {
  const Hosts& h = w.hosts;
  const auto body = shape_outlines(w);
  const auto envelope_body = shape_outlines(w, AreaBasis::envelope);
  std::vector<Share> shares;
  std::vector<Vec2> outline, a, b;
  Fields f;
  f.grid = grid;
  const size_t n = grid.size();
  f.envelope_solid_fraction.assign(n, 0.0);
  for (size_t i : hosts) {
    outline.clear();
    host_outline(w, body, i, outline);
    const double per_area = h.mass[i] / w.shapes[static_cast<size_t>(h.shape[i])].shape.area;
    for_each_overlap(outline, grid, a, b, [&](size_t c, double area) { shares.push_back({c, i, per_area * area, area}); });
    outline.clear();
    host_outline(w, envelope_body, i, outline);
    for_each_overlap(outline, grid, a, b, [&](size_t c, double area) { f.envelope_solid_fraction[c] += area; });
  }
  f.solid_fraction.assign(n, 0.0);
  f.vx.assign(n, 0.0);
  f.vy.assign(n, 0.0);
  f.temperature.assign(n, 0.0);
  f.mass.assign(n, 0.0);
  for (const Share& s : shares) {
    f.solid_fraction[s.cell] += s.area;
    f.mass[s.cell] += s.weight;
    f.vx[s.cell] += s.weight * h.vx[s.host];
    f.vy[s.cell] += s.weight * h.vy[s.host];
  }
  const double cell_area = grid.cell * grid.cell;
  for (size_t c = 0; c < n; ++c) {
    f.solid_fraction[c] /= cell_area;
    f.envelope_solid_fraction[c] /= cell_area;
    if (f.mass[c] > 0.0) f.vx[c] /= f.mass[c], f.vy[c] /= f.mass[c];
  }
  // Second pass about the cell's mean velocity: no cancellation of large squares.
  for (const Share& s : shares) {
    const double dx = h.vx[s.host] - f.vx[s.cell], dy = h.vy[s.host] - f.vy[s.cell];
    f.temperature[s.cell] += s.weight * (dx * dx + dy * dy);
  }
  for (size_t c = 0; c < n; ++c)
    if (f.mass[c] > 0.0) f.temperature[c] /= 2.0 * f.mass[c];
  return f;
}

double box_voidage(const World& w, Vec2 lo, Vec2 hi, AreaBasis basis) {
  const auto body = shape_outlines(w, basis);
  const std::vector<double> extent = outline_extents(body);  // an envelope outline may stand beyond the reach
  std::vector<Vec2> outline, a, b;
  double solid = 0.0;
  for (size_t i = 0; i < w.hosts.size(); ++i) {
    const double r = std::max(w.hosts.reach[i], extent[static_cast<size_t>(w.hosts.shape[i])]);
    const double x = w.hosts.x[i], y = w.hosts.y[i];
    if (x + r < lo.x || x - r > hi.x || y + r < lo.y || y - r > hi.y) continue;
    outline.clear();
    host_outline(w, body, i, outline);
    solid += clipped_area(outline, lo, hi, a, b);
  }
  return 1.0 - solid / ((hi.x - lo.x) * (hi.y - lo.y));
}

double orifice_voidage(const World& w, double orifice, AreaBasis basis) {
  return box_voidage(w, {-0.5 * orifice, 0.0}, {0.5 * orifice, orifice}, basis);
}

void FieldAverage::add(const Fields& f) {
  if (frames_ == 0) {
    grid_ = f.grid;
    for (auto* v : {&solid_, &envelope_solid_, &mass_, &px_, &py_, &mass_temperature_}) v->assign(f.grid.size(), 0.0);
  }
  ++frames_;
  for (size_t c = 0; c < f.grid.size(); ++c) {
    solid_[c] += f.solid_fraction[c];
    envelope_solid_[c] += f.envelope_solid_fraction[c];
    mass_[c] += f.mass[c];
    px_[c] += f.mass[c] * f.vx[c];
    py_[c] += f.mass[c] * f.vy[c];
    mass_temperature_[c] += f.mass[c] * f.temperature[c];
  }
}

Fields FieldAverage::mean() const {
  Fields f;
  f.grid = grid_;
  const size_t n = grid_.size();
  for (auto* v : {&f.solid_fraction, &f.envelope_solid_fraction, &f.vx, &f.vy, &f.temperature, &f.mass})
    v->assign(n, 0.0);
  if (frames_ == 0) return f;
  for (size_t c = 0; c < n; ++c) {
    f.solid_fraction[c] = solid_[c] / frames_;
    f.envelope_solid_fraction[c] = envelope_solid_[c] / frames_;
    f.mass[c] = mass_[c] / frames_;
    if (mass_[c] > 0.0) {
      f.vx[c] = px_[c] / mass_[c];
      f.vy[c] = py_[c] / mass_[c];
      f.temperature[c] = mass_temperature_[c] / mass_[c];
    }
  }
  return f;
}

}  // namespace sipdem
