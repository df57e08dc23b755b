#include "sipdem/neighbor/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sipdem {

namespace {
// The bits of v spread to the even positions: 0b1011 -> 0b01000101.
uint64_t spread_bits(uint32_t v) {
  uint64_t x = v;
  x = (x | (x << 16)) & 0x0000FFFF0000FFFFULL;
  x = (x | (x << 8)) & 0x00FF00FF00FF00FFULL;
  x = (x | (x << 4)) & 0x0F0F0F0F0F0F0F0FULL;
  x = (x | (x << 2)) & 0x3333333333333333ULL;
  x = (x | (x << 1)) & 0x5555555555555555ULL;
  return x;
}

uint32_t cell_coordinate(double v, double lo, double inv_cell) {
  // Clamped to the box: a host outside it sorts with the rim cells.
  const double c = std::floor((v - lo) * inv_cell);
  return static_cast<uint32_t>(std::clamp(c, 0.0, 4294967295.0));
}
}  // namespace

std::vector<int32_t> spatial_order(const Hosts& h, const NeighborSettings& s, double cell,
                                   const std::vector<char>& drop) {
  const double inv_cell = 1.0 / cell;
  std::vector<std::pair<uint64_t, int32_t>> keyed;
  keyed.reserve(h.size());
  for (size_t i = 0; i < h.size(); ++i) {
    if (!drop.empty() && drop[i]) continue;
    const uint64_t key = spread_bits(cell_coordinate(h.x[i], s.lo.x, inv_cell)) |
                         (spread_bits(cell_coordinate(h.y[i], s.lo.y, inv_cell)) << 1);
    keyed.emplace_back(key, static_cast<int32_t>(i));
  }
  std::sort(keyed.begin(), keyed.end());  // by key, then index: a total order
  std::vector<int32_t> order(keyed.size());
  for (size_t k = 0; k < keyed.size(); ++k) order[k] = keyed[k].second;
  return order;
}

}  // namespace sipdem
