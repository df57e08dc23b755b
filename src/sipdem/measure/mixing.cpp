#include "sipdem/measure/mixing.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "sipdem/geometry/cover.hpp"

namespace sipdem {

std::vector<int> species_counts(const std::vector<int32_t>& species, size_t n) {
  std::vector<int> out(n, 0);
  for (int32_t s : species) ++out[static_cast<size_t>(s)];
  return out;
}

double lacey_index(const World& w, double cell) {
  const Hosts& h = w.hosts;
  std::map<std::pair<int64_t, int64_t>, std::pair<int, int>> cells;  // (all, species 0) per cell
  int all = 0, first = 0;
  for (size_t i = 0; i < h.size(); ++i) {
    if (h.y[i] < 0.0) continue;
    const bool zero = w.shapes[static_cast<size_t>(h.shape[i])].species == 0;
    auto& c = cells[{static_cast<int64_t>(std::floor(h.x[i] / cell)), static_cast<int64_t>(std::floor(h.y[i] / cell))}];
    ++c.first;
    c.second += zero;
    ++all;
    first += zero;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (all == 0) return nan;
  const double p = static_cast<double>(first) / all;
  const double mean_n = static_cast<double>(all) / static_cast<double>(cells.size());
  if (first == 0 || first == all || mean_n <= 1.0) return nan;
  double s2 = 0.0;
  for (const auto& [key, c] : cells) {
    const double x = static_cast<double>(c.second) / c.first - p;
    s2 += c.first * x * x;
  }
  s2 /= all;
  const double s0 = p * (1.0 - p), sr = s0 / mean_n;
  return (s0 - s2) / (s0 - sr);
}

double bed_area(const World& w, double y_floor, AreaBasis basis) {
  std::vector<double> area;
  area.reserve(w.shapes.size());
  for (const HostShape& s : w.shapes)
    // a spheropolygon's dilated core is its envelope, of area A
    area.push_back(basis == AreaBasis::envelope && s.spheropolygon.core.empty() ? cover_geometry(s.decoration).envelope_area
                                                                                : s.shape.area);
  double sum = 0.0;
  for (size_t i = 0; i < w.hosts.size(); ++i)
    if (w.hosts.y[i] >= y_floor) sum += area[static_cast<size_t>(w.hosts.shape[i])];
  return sum;
}

}  // namespace sipdem
