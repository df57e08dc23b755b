#include "sipdem/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

#include <omp.h>

namespace sipdem {

Vec2 closest_point_on_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  if (ab.x == 0.0 && ab.y == 0.0) return a;  // a point (a disc wall)
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return a + ab * t;
}

namespace {

// Hosts binned by centroid on a grid of cells no smaller than the largest host-pair
// cutoff, so the partners of a host lie in its own and the eight surrounding cells.
struct HostGrid {
  Vec2 lo;
  double inv_cell = 0.0;
  int nx = 1, ny = 1;
  std::vector<int32_t> start;  // size nx*ny + 1
  std::vector<int32_t> items;  // host indices, ascending within a cell

  // Clamped to the rim: clamping keeps near hosts in the same or adjacent cells.
  int cx(double x) const { return std::clamp(static_cast<int>((x - lo.x) * inv_cell), 0, nx - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>((y - lo.y) * inv_cell), 0, ny - 1); }
};

HostGrid bin_hosts(const Hosts& h, const NeighborSettings& s, double cell) {
  HostGrid g;
  g.lo = s.lo;
  g.inv_cell = 1.0 / cell;
  g.nx = std::max(1, static_cast<int>(std::ceil((s.hi.x - s.lo.x) / cell)));
  g.ny = std::max(1, static_cast<int>(std::ceil((s.hi.y - s.lo.y) / cell)));
  const size_t n = h.size();
  std::vector<int32_t> cell_of(n);
  g.start.assign(static_cast<size_t>(g.nx) * g.ny + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    cell_of[i] = g.cy(h.y[i]) * g.nx + g.cx(h.x[i]);
    ++g.start[static_cast<size_t>(cell_of[i]) + 1];
  }
  for (size_t c = 1; c < g.start.size(); ++c) g.start[c] += g.start[c - 1];
  g.items.resize(n);
  std::vector<int32_t> fill(g.start.begin(), g.start.end() - 1);
  for (size_t i = 0; i < n; ++i) g.items[static_cast<size_t>(fill[static_cast<size_t>(cell_of[i])]++)] = static_cast<int32_t>(i);
  return g;
}

// bound_i = max over the host's sub-spheres of |x_m - X_i| + r_m, from where they are
// now (a siphpm sub-sphere may stand off its anchor). Every point of a sub-sphere lies
// within bound_i of X_i, which makes the two prunings below exact: if sub-spheres a of
// A and b of B are within r_a + r_b + skin, then |x_a - X_B| < bound_B + r_a + skin and
// |X_A - X_B| < bound_A + bound_B + skin.
std::vector<double> host_bounds(const World& w) {
  const Hosts& h = w.hosts;
  const SubSpheres& b = w.subs;
  std::vector<double> bound(h.size(), 0.0);
  const long n = static_cast<long>(h.size());
#pragma omp parallel for schedule(static)
  for (long il = 0; il < n; ++il) {
    const size_t i = static_cast<size_t>(il);
    const size_t m0 = static_cast<size_t>(h.sub_begin[i]), m1 = m0 + static_cast<size_t>(h.sub_count[i]);
    double r = 0.0;
    // sqrt, not hypot: the lengths are far from overflow, and hypot's extra care is
    // not needed in this hot loop.
    for (size_t m = m0; m < m1; ++m) {
      const double dx = b.x[m] - h.x[i], dy = b.y[m] - h.y[i];
      r = std::max(r, std::sqrt(dx * dx + dy * dy) + b.radius[m]);
    }
    bound[i] = r;
  }
  return bound;
}

// The sub-spheres of host `of` whose centres are within bound_other + r_m + skin of the
// other host's centroid: the only ones that can have a partner on it.
void facing_subspheres(const World& w, size_t of, Vec2 other, double other_bound, double skin,
                       std::vector<int32_t>& out) {
  const Hosts& h = w.hosts;
  const SubSpheres& b = w.subs;
  const size_t m0 = static_cast<size_t>(h.sub_begin[of]), m1 = m0 + static_cast<size_t>(h.sub_count[of]);
  out.resize(m1 - m0);
  size_t kept = 0;
  for (size_t m = m0; m < m1; ++m) {  // every slot written, the count advanced on a hit: no branch
    const double dx = b.x[m] - other.x, dy = b.y[m] - other.y;
    const double cut = other_bound + b.radius[m] + skin;
    out[kept] = static_cast<int32_t>(m);
    kept += dx * dx + dy * dy < cut * cut;
  }
  out.resize(kept);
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
  // Sub-spheres of a host are contiguous and in host order, so every pair of hosts
  // A < B gives pairs a < b: the pair search can run host by host.
  for (size_t i = 1; i < h.size(); ++i)
    if (h.sub_begin[i] != h.sub_begin[i - 1] + h.sub_count[i - 1])
      throw std::logic_error("build_neighbor_list: sub-spheres are not in host order");
  const bool pieces = s.manifold_history && has_piece_shapes(w);
  const std::vector<double> bound = host_bounds(w);
  const double bound_max = h.size() ? *std::max_element(bound.begin(), bound.end()) : 0.0;
  const HostGrid g = bin_hosts(h, s, std::max(2.0 * bound_max + s.skin, 1e-12));

  // The old number of each new sub-sphere (-1: new), for carrying the histories over.
  const long old_n = old.row_begin.empty() ? 0 : static_cast<long>(old.row_begin.size()) - 1;
  std::vector<int32_t> old_of_new(static_cast<size_t>(n), -1);
#pragma omp parallel for schedule(static)
  for (long o = 0; o < old_n; ++o) {  // sub_map is one to one: no two writes meet
    const int32_t nw = sub_map ? (*sub_map)[static_cast<size_t>(o)] : static_cast<int32_t>(o);
    if (nw >= 0 && nw < n) old_of_new[static_cast<size_t>(nw)] = static_cast<int32_t>(o);
  }

  list.skin = s.skin;
  list.builds = old.builds + 1;
  list.host_work.share = old.host_work.share;  // the threads' speeds, not the list's
  list.row_begin.assign(static_cast<size_t>(n) + 1, 0);

  // One search pass, host by host: for each host A, the hosts B > A within reach
  // (host grid), then the facing sub-spheres of each side, then the pairs among them.
  // Each thread takes a contiguous block of hosts (so of rows) and appends its
  // partners to its own buffer; the blocks are then concatenated in row order, so the
  // list is the same for any thread count. Compared with binning all sub-spheres, this
  // never looks at the many pairs within one host, nor at a clump's far side.
  const long n_hosts = static_cast<long>(h.size());
  std::vector<std::vector<int32_t>> block_partners;
#pragma omp parallel
  {
#pragma omp single
    block_partners.resize(static_cast<size_t>(omp_get_num_threads()));
    const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
    const long lo = n_hosts * tid / nt, hi = n_hosts * (tid + 1) / nt;
    std::vector<int32_t>& mine = block_partners[static_cast<size_t>(tid)];
    mine.clear();
    std::vector<int32_t> near_hosts, side_a, side_b;
    std::vector<std::pair<int32_t, int32_t>> pairs;
    for (long ia = lo; ia < hi; ++ia) {
      const size_t A = static_cast<size_t>(ia);
      const Vec2 XA{h.x[A], h.y[A]};
      near_hosts.clear();
      const int cx = g.cx(XA.x), cy = g.cy(XA.y);
      for (int y = std::max(0, cy - 1); y <= std::min(g.ny - 1, cy + 1); ++y)
        for (int x = std::max(0, cx - 1); x <= std::min(g.nx - 1, cx + 1); ++x) {
          const size_t c = static_cast<size_t>(y) * g.nx + x;
          for (int32_t k = g.start[c]; k < g.start[c + 1]; ++k) {
            const size_t B = static_cast<size_t>(g.items[static_cast<size_t>(k)]);
            if (B <= A) continue;
            const double dx = XA.x - h.x[B], dy = XA.y - h.y[B];
            const double cut = bound[A] + bound[B] + s.skin;
            if (dx * dx + dy * dy < cut * cut) near_hosts.push_back(static_cast<int32_t>(B));
          }
        }
      pairs.clear();
      for (int32_t Bi : near_hosts) {
        const size_t B = static_cast<size_t>(Bi);
        facing_subspheres(w, A, {h.x[B], h.y[B]}, bound[B], s.skin, side_a);
        if (side_a.empty()) continue;
        facing_subspheres(w, B, XA, bound[A], s.skin, side_b);
        size_t kept = pairs.size();
        pairs.resize(kept + side_a.size() * side_b.size());
        for (int32_t a : side_a)
          for (int32_t bb : side_b) {  // as in facing_subspheres, without a branch
            const size_t ua = static_cast<size_t>(a), ub = static_cast<size_t>(bb);
            const double dx = b.x[ua] - b.x[ub], dy = b.y[ua] - b.y[ub];
            const double cut = b.radius[ua] + b.radius[ub] + s.skin;
            pairs[kept] = {a, bb};
            kept += dx * dx + dy * dy < cut * cut;
          }
        pairs.resize(kept);
      }
      std::sort(pairs.begin(), pairs.end());  // by row, then partner
      for (const auto& [a, bb] : pairs) {
        mine.push_back(bb);
        ++list.row_begin[static_cast<size_t>(a)];
      }
    }

    // The thread's hosts own a contiguous range of rows, so of pairs: once the row
    // offsets are summed, each thread copies its block in place and carries the
    // tangential springs of its rows over.
#pragma omp barrier
#pragma omp single
    {
      prefix_sum(list.row_begin);
      list.partner.resize(static_cast<size_t>(list.row_begin.back()));
      list.history.resize(list.partner.size());
      list.manifold_history.assign(s.manifold_history ? list.partner.size() : 0, ManifoldHistory{});
      list.piece_history.assign(pieces ? list.partner.size() : 0, PieceHistory{});
    }
    if (lo < hi) {
      const long r0 = h.sub_begin[static_cast<size_t>(lo)];
      const long r1 = h.sub_begin[static_cast<size_t>(hi - 1)] + h.sub_count[static_cast<size_t>(hi - 1)];
      std::copy(mine.begin(), mine.end(), list.partner.begin() + list.row_begin[static_cast<size_t>(r0)]);
      std::fill(list.history.begin() + list.row_begin[static_cast<size_t>(r0)],
                list.history.begin() + list.row_begin[static_cast<size_t>(r1)], 0.0);
      // A pair (i, j) of the new list was the pair (min, max) of the old numbers of i
      // and j: look it up in that old row, sorted by partner. The renumbering may be any
      // permutation (a spatial re-sort), not only the order-keeping one of a removal, so
      // the old pair may sit in either sub-sphere's row. Its spring is copied as it is:
      // the scalar spring along t = perp(n) is the same whichever side is first (n, t and
      // v_rel all flip, v_t = v_rel.t does not; contact_law.hpp). One binary search per
      // pair per build over rows of a few entries; nothing per step.
      for (long i = r0; i < r1; ++i) {
        const int32_t oi = old_of_new[static_cast<size_t>(i)];
        if (oi < 0) continue;
        for (int32_t k = list.row_begin[static_cast<size_t>(i)]; k < list.row_begin[static_cast<size_t>(i) + 1]; ++k) {
          const int32_t oj = old_of_new[static_cast<size_t>(list.partner[static_cast<size_t>(k)])];
          if (oj < 0) continue;
          const size_t row = static_cast<size_t>(std::min(oi, oj));
          const auto first = old.partner.begin() + old.row_begin[row];
          const auto last = old.partner.begin() + old.row_begin[row + 1];
          const auto at = std::lower_bound(first, last, std::max(oi, oj));
          if (at == last || *at != std::max(oi, oj)) continue;
          const size_t from = static_cast<size_t>(at - old.partner.begin());
          list.history[static_cast<size_t>(k)] = old.history[from];
          // keyed by the hosts' ids, not their order (spheropolygon_forces.hpp): copied as is
          if (s.manifold_history && from < old.manifold_history.size())
            list.manifold_history[static_cast<size_t>(k)] = old.manifold_history[from];
          if (pieces && from < old.piece_history.size())
            list.piece_history[static_cast<size_t>(k)] = old.piece_history[from];
        }
      }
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
  // with the walls of each sub-sphere in index order; hosts in parallel (f writes only
  // at the sub-sphere it is given).
  auto for_each_near_wall = [&](auto&& f) {
#pragma omp parallel for schedule(static)
    for (long il = 0; il < n_hosts; ++il) {
      const size_t i = static_cast<size_t>(il);
      const Vec2 X{h.x[i], h.y[i]};
      const size_t m0 = static_cast<size_t>(h.sub_begin[i]), m1 = m0 + static_cast<size_t>(h.sub_count[i]);
      for (size_t wi = 0; wi < w.walls.size(); ++wi) {
        const Wall& wl = w.walls[wi];
        const Vec2 dh = X - closest_point_on_segment(X, wl.a, wl.b);
        const double host_cut = h.reach[i] + s.skin + wl.radius;
        if (!wl.active || dot(dh, dh) >= host_cut * host_cut) continue;
        for (size_t m = m0; m < m1; ++m) {
          const Vec2 p{b.x[m], b.y[m]};
          const Vec2 d = p - closest_point_on_segment(p, wl.a, wl.b);
          const double cut = b.radius[m] + s.skin + wl.radius;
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
  list.wall_manifold_history.assign(s.manifold_history ? list.wall.size() : 0, ManifoldHistory{});
  list.wall_piece_history.assign(pieces ? list.wall.size() : 0, PieceHistory{});
  std::vector<int32_t> fill(list.wall_begin.begin(), list.wall_begin.end() - 1);
  for_each_near_wall([&](size_t m, int32_t wi) {
    const size_t out = static_cast<size_t>(fill[m]++);
    list.wall[out] = wi;
    const int32_t o = old_of_new[m];
    if (o < 0) return;
    for (int32_t k = old.wall_begin[static_cast<size_t>(o)]; k < old.wall_begin[static_cast<size_t>(o) + 1]; ++k) {
      const size_t from = static_cast<size_t>(k);
      if (old.wall[from] != wi) continue;
      list.wall_history[out] = old.wall_history[from];
      if (s.manifold_history && from < old.wall_manifold_history.size())
        list.wall_manifold_history[out] = old.wall_manifold_history[from];
      if (pieces && from < old.wall_piece_history.size()) list.wall_piece_history[out] = old.wall_piece_history[from];
    }
  });

  index_listed_subspheres(h, list);
  reset_clearances(s, h.size(), list);
  list.x_ref = h.x;
  list.y_ref = h.y;
  list.angle_ref = h.angle;
}

void reset_clearances(const NeighborSettings& s, size_t hosts, NeighborList& list) {
  list.host_travel.assign(s.manifold_history ? hosts : 0, 0.0);
  list.pair_clearance.assign(s.manifold_history ? list.partner.size() : 0, 0.0);
  list.wall_clearance.assign(s.manifold_history ? list.wall.size() : 0, 0.0);
}

namespace {
// The sub-spheres m with keep(m), host by host in ascending order, as CSR (begin, subs).
template <class Keep>
void index_subspheres(const Hosts& h, Keep keep, std::vector<int32_t>& begin, std::vector<int32_t>& subs) {
  const long n = static_cast<long>(h.size());
  begin.assign(h.size() + 1, 0);
  // Count per host, sum the offsets, then fill per host: hosts in parallel.
#pragma omp parallel for schedule(static)
  for (long il = 0; il < n; ++il) {
    const size_t i = static_cast<size_t>(il), m0 = static_cast<size_t>(h.sub_begin[i]);
    int32_t c = 0;
    for (size_t m = m0; m < m0 + static_cast<size_t>(h.sub_count[i]); ++m) c += keep(m) ? 1 : 0;
    begin[i] = c;
  }
  prefix_sum(begin);
  subs.resize(static_cast<size_t>(begin.back()));
#pragma omp parallel for schedule(static)
  for (long il = 0; il < n; ++il) {
    const size_t i = static_cast<size_t>(il), m0 = static_cast<size_t>(h.sub_begin[i]);
    size_t out = static_cast<size_t>(begin[i]);
    for (size_t m = m0; m < m0 + static_cast<size_t>(h.sub_count[i]); ++m)
      if (keep(m)) subs[out++] = static_cast<int32_t>(m);
  }
}
}  // namespace

void index_listed_subspheres(const Hosts& h, NeighborList& list) {
  auto listed = [&](size_t m) {
    return list.row_begin[m + 1] > list.row_begin[m] || list.wall_begin[m + 1] > list.wall_begin[m];
  };
  index_subspheres(h, listed, list.listed_sub_begin, list.listed_sub);
  // A host's work in pair visits: a few for itself (its pose, its sums), one per listed
  // sub-sphere, per pair on either side and per wall, and touch_cost more per pair or wall
  // whose spring is set (it touched at the last step): the contact law costs several
  // distance tests.
  constexpr int64_t host_cost = 2, touch_cost = 3;
  const auto touched = [&](const std::vector<double>& spring, const std::vector<ManifoldHistory>& manifold, size_t k) {
    return (k < spring.size() && spring[k] != 0.0) || (k < manifold.size() && manifold[k].feature[0] >= 0);
  };
  const long n = static_cast<long>(h.size());
  std::vector<int64_t>& work_prefix = list.host_work.prefix;
  work_prefix.assign(h.size() + 1, 0);
#pragma omp parallel for schedule(static)
  for (long il = 0; il < n; ++il) {
    const size_t i = static_cast<size_t>(il);
    const size_t m0 = static_cast<size_t>(h.sub_begin[i]), m1 = m0 + static_cast<size_t>(h.sub_count[i]);
    int64_t work = host_cost + (list.listed_sub_begin[i + 1] - list.listed_sub_begin[i]);
    for (size_t k = static_cast<size_t>(list.row_begin[m0]); k < static_cast<size_t>(list.row_begin[m1]); ++k)
      work += 1 + (touched(list.history, list.manifold_history, k) ? touch_cost : 0);
    for (size_t k = static_cast<size_t>(list.wall_begin[m0]); k < static_cast<size_t>(list.wall_begin[m1]); ++k)
      work += 1 + (touched(list.wall_history, list.wall_manifold_history, k) ? touch_cost : 0);
    for (int32_t c = list.col_begin[m0]; c < list.col_begin[m1]; ++c) {
      const size_t k = static_cast<size_t>(list.col_pair[static_cast<size_t>(c)]);
      work += 1 + (touched(list.history, list.manifold_history, k) ? 1 : 0);
    }
    work_prefix[i + 1] = work;
  }
  std::partial_sum(work_prefix.begin(), work_prefix.end(), work_prefix.begin());
}

void HostDisplacement::merge(const HostDisplacement& o) {
  worst = std::max(worst, o.worst);
  turn_max = std::max(turn_max, o.turn_max);
  lo_x = std::min(lo_x, o.lo_x);
  hi_x = std::max(hi_x, o.hi_x);
  lo_y = std::min(lo_y, o.lo_y);
  hi_y = std::max(hi_y, o.hi_y);
  poses_listed = poses_listed && o.poses_listed;
}

double HostDisplacement::staleness(const NeighborList& list, double deviation) const {
  if (!poses_listed) return HUGE_VAL;
  // no host: an empty box, no pair
  const double diagonal = lo_x <= hi_x ? std::sqrt((hi_x - lo_x) * (hi_x - lo_x) + (hi_y - lo_y) * (hi_y - lo_y)) : 0.0;
  const double off_anchor = deviation + list.deviation_ref;
  const double pair = std::min(2.0 * worst, diagonal + 2.0 * turn_max) + 2.0 * off_anchor;
  const double wall = worst + off_anchor;  // walls do not move
  return std::max(pair, wall) / list.skin;
}

double list_staleness(const World& w, const NeighborList& list, double deviation) {
  const Hosts& h = w.hosts;
  if (list.x_ref.size() != h.size()) return HUGE_VAL;
  const long n = static_cast<long>(h.size());
  HostDisplacement moved;
#pragma omp parallel for schedule(static) reduction(merge : moved)
  for (long il = 0; il < n; ++il) moved.add(h, list, static_cast<size_t>(il));
  return moved.staleness(list, deviation);
}

}  // namespace sipdem
