#include "sipdem/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

namespace sipdem {

Vec2 closest_point_on_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return a + ab * t;
}

namespace {

struct CellGrid {
  Vec2 lo;
  double inv_cell = 0.0;
  int nx = 1, ny = 1;
  std::vector<int32_t> start;  // size nx*ny + 1
  std::vector<int32_t> items;  // sub-sphere indices, ascending within a cell

  int cx(double x) const { return std::clamp(static_cast<int>((x - lo.x) * inv_cell), 0, nx - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>((y - lo.y) * inv_cell), 0, ny - 1); }
};

CellGrid bin_subspheres(const SubSpheres& b, const NeighborSettings& s, double cell) {
  CellGrid g;
  g.lo = s.lo;
  g.inv_cell = 1.0 / cell;
  g.nx = std::max(1, static_cast<int>(std::ceil((s.hi.x - s.lo.x) / cell)));
  g.ny = std::max(1, static_cast<int>(std::ceil((s.hi.y - s.lo.y) / cell)));
  const size_t n = b.size();
  std::vector<int32_t> cell_of(n);
  g.start.assign(static_cast<size_t>(g.nx) * g.ny + 1, 0);
  for (size_t m = 0; m < n; ++m) {
    cell_of[m] = g.cy(b.y[m]) * g.nx + g.cx(b.x[m]);
    ++g.start[static_cast<size_t>(cell_of[m]) + 1];
  }
  for (size_t c = 1; c < g.start.size(); ++c) g.start[c] += g.start[c - 1];
  g.items.resize(n);
  std::vector<int32_t> fill(g.start.begin(), g.start.end() - 1);
  for (size_t m = 0; m < n; ++m) g.items[static_cast<size_t>(fill[static_cast<size_t>(cell_of[m])]++)] = static_cast<int32_t>(m);
  return g;
}

// Calls f(j) for every candidate partner j > i of sub-sphere i within the cutoff.
template <class F>
void for_each_candidate(const SubSpheres& b, const CellGrid& g, double skin, size_t i, F&& f) {
  const double xi = b.x[i], yi = b.y[i], ri = b.radius[i];
  const int32_t hi = b.host[i];
  const int cx = g.cx(xi), cy = g.cy(yi);
  for (int y = std::max(0, cy - 1); y <= std::min(g.ny - 1, cy + 1); ++y)
    for (int x = std::max(0, cx - 1); x <= std::min(g.nx - 1, cx + 1); ++x) {
      const size_t c = static_cast<size_t>(y) * g.nx + x;
      for (int32_t k = g.start[c]; k < g.start[c + 1]; ++k) {
        const int32_t j = g.items[static_cast<size_t>(k)];
        if (j <= static_cast<int32_t>(i) || b.host[static_cast<size_t>(j)] == hi) continue;
        const double dx = xi - b.x[static_cast<size_t>(j)], dy = yi - b.y[static_cast<size_t>(j)];
        const double cut = ri + b.radius[static_cast<size_t>(j)] + skin;
        if (dx * dx + dy * dy < cut * cut) f(j);
      }
    }
}

void prefix_sum(std::vector<int32_t>& v) {
  int32_t run = 0;
  for (int32_t& x : v) {
    const int32_t c = x;
    x = run;
    run += c;
  }
}

}  // namespace

void build_neighbor_list(const World& w, const NeighborSettings& s, const NeighborList& old, NeighborList& list,
                         const std::vector<int32_t>* sub_map) {
  const SubSpheres& b = w.subs;
  const Hosts& h = w.hosts;
  const long n = static_cast<long>(b.size());
  double r_max = 0.0;
  for (double r : b.radius) r_max = std::max(r_max, r);
  const CellGrid g = bin_subspheres(b, s, std::max(2.0 * r_max + s.skin, 1e-12));

  // The old list in the new numbering, for the history merge.
  const size_t old_n = old.row_begin.empty() ? 0 : old.row_begin.size() - 1;
  std::vector<int32_t> old_of_new(static_cast<size_t>(n), -1);
  for (size_t o = 0; o < old_n; ++o) {
    const int32_t nw = sub_map ? (*sub_map)[o] : static_cast<int32_t>(o);
    if (nw >= 0 && nw < n) old_of_new[static_cast<size_t>(nw)] = static_cast<int32_t>(o);
  }
  auto renumber = [&](int32_t o) { return sub_map ? (*sub_map)[static_cast<size_t>(o)] : o; };

  list.skin = s.skin;
  list.builds = old.builds + 1;
  list.row_begin.assign(static_cast<size_t>(n) + 1, 0);

  // One search pass: each thread takes a contiguous block of rows and appends its
  // partners to its own buffer; the blocks are then concatenated in row order, so the
  // list is the same for any thread count.
  std::vector<std::vector<int32_t>> block_partners;
#pragma omp parallel
  {
#pragma omp single
    block_partners.resize(static_cast<size_t>(omp_get_num_threads()));
    const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
    const long lo = n * tid / nt, hi = n * (tid + 1) / nt;
    std::vector<int32_t>& mine = block_partners[static_cast<size_t>(tid)];
    mine.clear();
    for (long i = lo; i < hi; ++i) {
      const size_t start = mine.size();
      for_each_candidate(b, g, s.skin, static_cast<size_t>(i), [&](int32_t j) { mine.push_back(j); });
      std::sort(mine.begin() + static_cast<long>(start), mine.end());
      list.row_begin[static_cast<size_t>(i)] = static_cast<int32_t>(mine.size() - start);
    }
  }
  prefix_sum(list.row_begin);
  list.partner.clear();
  for (const auto& block : block_partners) list.partner.insert(list.partner.end(), block.begin(), block.end());
  list.history.assign(list.partner.size(), 0.0);

  // Carry the tangential springs over: merge each new row with the old row of the same
  // sub-sphere, both sorted by partner.
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const int32_t o = old_of_new[static_cast<size_t>(i)];
    if (o < 0) continue;
    int32_t k_old = old.row_begin[static_cast<size_t>(o)];
    const int32_t k_end = old.row_begin[static_cast<size_t>(o) + 1];
    for (int32_t k = list.row_begin[static_cast<size_t>(i)]; k < list.row_begin[static_cast<size_t>(i) + 1]; ++k) {
      const int32_t j = list.partner[static_cast<size_t>(k)];
      while (k_old < k_end && renumber(old.partner[static_cast<size_t>(k_old)]) < j) ++k_old;
      if (k_old < k_end && renumber(old.partner[static_cast<size_t>(k_old)]) == j)
        list.history[static_cast<size_t>(k)] = old.history[static_cast<size_t>(k_old)];
    }
  }

  // Transpose: for each j, the pairs k in which it is the partner, in increasing k.
  list.col_begin.assign(static_cast<size_t>(n) + 1, 0);
  for (int32_t j : list.partner) ++list.col_begin[static_cast<size_t>(j)];
  prefix_sum(list.col_begin);
  list.col_pair.resize(list.partner.size());
  {
    std::vector<int32_t> next(list.col_begin.begin(), list.col_begin.end() - 1);
    for (size_t k = 0; k < list.partner.size(); ++k)
      list.col_pair[static_cast<size_t>(next[static_cast<size_t>(list.partner[k])]++)] = static_cast<int32_t>(k);
  }

  // Walls near each sub-sphere. Walls are few; a host farther than reach + skin from a
  // wall has no sub-sphere near it, which skips most sub-spheres at once. Calls f(m, wall)
  // with the walls of each sub-sphere in index order.
  auto for_each_near_wall = [&](auto&& f) {
    for (size_t i = 0; i < h.size(); ++i) {
      const Vec2 X{h.x[i], h.y[i]};
      const size_t m0 = static_cast<size_t>(h.sub_begin[i]), m1 = m0 + static_cast<size_t>(h.sub_count[i]);
      for (size_t wi = 0; wi < w.walls.size(); ++wi) {
        const Wall& wl = w.walls[wi];
        const Vec2 dh = X - closest_point_on_segment(X, wl.a, wl.b);
        const double host_cut = h.reach[i] + s.skin;
        if (!wl.active || dot(dh, dh) >= host_cut * host_cut) continue;
        for (size_t m = m0; m < m1; ++m) {
          const Vec2 p{b.x[m], b.y[m]};
          const Vec2 d = p - closest_point_on_segment(p, wl.a, wl.b);
          const double cut = b.radius[m] + s.skin;
          if (dot(d, d) < cut * cut) f(m, static_cast<int32_t>(wi));
        }
      }
    }
  };
  list.wall_begin.assign(static_cast<size_t>(n) + 1, 0);
  for_each_near_wall([&](size_t m, int32_t) { ++list.wall_begin[m]; });
  prefix_sum(list.wall_begin);
  list.wall.resize(static_cast<size_t>(list.wall_begin.back()));
  list.wall_history.assign(list.wall.size(), 0.0);
  std::vector<int32_t> fill(list.wall_begin.begin(), list.wall_begin.end() - 1);
  for_each_near_wall([&](size_t m, int32_t wi) {
    const size_t out = static_cast<size_t>(fill[m]++);
    list.wall[out] = wi;
    const int32_t o = old_of_new[m];
    if (o < 0) return;
    for (int32_t k = old.wall_begin[static_cast<size_t>(o)]; k < old.wall_begin[static_cast<size_t>(o) + 1]; ++k)
      if (old.wall[static_cast<size_t>(k)] == wi) list.wall_history[out] = old.wall_history[static_cast<size_t>(k)];
  });

  list.x_ref = h.x;
  list.y_ref = h.y;
  list.angle_ref = h.angle;
}

bool needs_rebuild(const World& w, const NeighborList& list, double deviation) {
  const Hosts& h = w.hosts;
  if (list.x_ref.size() != h.size()) return true;
  const double limit = 0.5 * list.skin;
  const long n = static_cast<long>(h.size());
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (long il = 0; il < n; ++il) {
    const size_t i = static_cast<size_t>(il);
    const double dx = h.x[i] - list.x_ref[i], dy = h.y[i] - list.y_ref[i];
    worst = std::max(worst, std::sqrt(dx * dx + dy * dy) + h.reach[i] * std::abs(h.angle[i] - list.angle_ref[i]));
  }
  return worst + deviation + list.deviation_ref > limit;
}

}  // namespace sipdem
