#include "sipdem/measure/coordination.hpp"

#include <algorithm>
#include <cmath>

namespace sipdem {

namespace {

// Piece q of host i's spheropolygon core in the world frame, into `out` (kMaxCoreVertices long).
int world_core(const World& w, size_t i, size_t q, Vec2* out) {
  const Hosts& h = w.hosts;
  const Rotation r = host_rotation(h.angle[i]);
  return world_piece(w.shapes[static_cast<size_t>(h.shape[i])].spheropolygon, q, Vec2{h.x[i], h.y[i]}, r.cos, r.sin,
                     out);
}

bool hosts_touch(const World& w, size_t i, size_t j) {
  const Hosts& h = w.hosts;
  const SubSpheres& b = w.subs;
  const Spheropolygon& si = w.shapes[static_cast<size_t>(h.shape[i])].spheropolygon;
  if (!si.core.empty()) {  // spheropolygons: their cores' pieces, not the proxy discs
    const Spheropolygon& sj = w.shapes[static_cast<size_t>(h.shape[j])].spheropolygon;
    Vec2 ci[kMaxCoreVertices], cj[kMaxCoreVertices];
    for (size_t p = 0; p < si.piece_count(); ++p)
      for (size_t q = 0; q < sj.piece_count(); ++q) {
        const int ni = world_core(w, i, p, ci), nj = world_core(w, j, q, cj);
        if (collide_spheropolygons(ci, ni, si.rounding, cj, nj, sj.rounding).count > 0) return true;
      }
    return false;
  }
  const size_t bi = static_cast<size_t>(h.sub_begin[i]), ei = bi + static_cast<size_t>(h.sub_count[i]);
  const size_t bj = static_cast<size_t>(h.sub_begin[j]), ej = bj + static_cast<size_t>(h.sub_count[j]);
  for (size_t m = bi; m < ei; ++m)
    for (size_t n = bj; n < ej; ++n) {
      const double dx = b.x[m] - b.x[n], dy = b.y[m] - b.y[n], r = b.radius[m] + b.radius[n];
      if (dx * dx + dy * dy < r * r) return true;
    }
  return false;
}

}  // namespace

std::vector<int32_t> coordination_numbers(const World& w) {
  const Hosts& h = w.hosts;
  const size_t n = h.size();
  std::vector<int32_t> z(n, 0);
  if (n < 2) return z;
  // A sub-sphere may stand off its anchor (siphpm) by a fraction of its radius: add the
  // largest radius to the reach so that no touching pair is missed.
  const double r_sub = *std::max_element(w.subs.radius.begin(), w.subs.radius.end());
  const double reach = *std::max_element(h.reach.begin(), h.reach.end()) + r_sub;
  const double cell = 2.0 * reach;
  const double x0 = *std::min_element(h.x.begin(), h.x.end()), y0 = *std::min_element(h.y.begin(), h.y.end());
  const double x1 = *std::max_element(h.x.begin(), h.x.end()), y1 = *std::max_element(h.y.begin(), h.y.end());
  const int nx = static_cast<int>((x1 - x0) / cell) + 1, ny = static_cast<int>((y1 - y0) / cell) + 1;
  auto cx = [&](size_t i) { return static_cast<int>((h.x[i] - x0) / cell); };
  auto cy = [&](size_t i) { return static_cast<int>((h.y[i] - y0) / cell); };
  // Counting sort of the hosts by cell.
  std::vector<int32_t> begin(static_cast<size_t>(nx) * static_cast<size_t>(ny) + 1, 0), order(n);
  for (size_t i = 0; i < n; ++i) ++begin[static_cast<size_t>(cy(i) * nx + cx(i)) + 1];
  for (size_t c = 1; c < begin.size(); ++c) begin[c] += begin[c - 1];
  std::vector<int32_t> fill(begin.begin(), begin.end() - 1);
  for (size_t i = 0; i < n; ++i) order[static_cast<size_t>(fill[static_cast<size_t>(cy(i) * nx + cx(i))]++)] = static_cast<int32_t>(i);

  for (size_t i = 0; i < n; ++i) {
    const int ix = cx(i), iy = cy(i);
    for (int jy = std::max(0, iy - 1); jy <= std::min(ny - 1, iy + 1); ++jy)
      for (int jx = std::max(0, ix - 1); jx <= std::min(nx - 1, ix + 1); ++jx) {
        const size_t c = static_cast<size_t>(jy * nx + jx);
        for (int32_t k = begin[c]; k < begin[c + 1]; ++k) {
          const size_t j = static_cast<size_t>(order[static_cast<size_t>(k)]);
          if (j <= i) continue;
          const double dx = h.x[i] - h.x[j], dy = h.y[i] - h.y[j];
          const double rr = h.reach[i] + h.reach[j] + 2.0 * r_sub;
          if (dx * dx + dy * dy >= rr * rr || !hosts_touch(w, i, j)) continue;
          ++z[i];
          ++z[j];
        }
      }
  }
  return z;
}

}  // namespace sipdem
