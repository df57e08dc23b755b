// The broad phase against brute force, and contact histories through removals and
// spatial re-sorts (neighbor/neighbor_list.hpp, neighbor/spatial_order.hpp).
//
// The world: 120 hexagons of the default size on a jittered grid, packed closer than
// their diameter so that neighbouring hosts overlap by a few sub-spheres, at random
// angles. The pair list must hold exactly the pairs of sub-spheres of different hosts
// within r_a + r_b + skin; a re-sort and a removal renumber the sub-spheres, and every
// tangential spring must follow its pair of sub-spheres to the new numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "sipdem/neighbor/neighbor_list.hpp"
#include "sipdem/neighbor/spatial_order.hpp"
#include "sipdem/world/world.hpp"

#include "paper_grain.hpp"

namespace sipdem {
namespace {

using grain::kDs;
constexpr double kSkin = 0.5 * kDs;

struct Scene {
  World w;
  NeighborSettings s;
};

Scene jittered_hexagons(int nx, int ny, unsigned seed) {
  Scene sc;
  sc.w.shapes.push_back(grain::host_shape(ShapeDef{6, grain::kArea}));
  const double reach = sc.w.shapes[0].decoration.max_reach;
  const double pitch = 1.85 * reach;  // closer than 2 reach: corners interlock
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.1 * reach, 0.1 * reach), turn(0.0, 6.283185307179586);
  // Insertion order runs across the grid in a shuffled order, so memory order starts far
  // from spatial order.
  std::vector<int> cells(static_cast<size_t>(nx * ny));
  std::iota(cells.begin(), cells.end(), 0);
  std::shuffle(cells.begin(), cells.end(), rng);
  for (int c : cells)
    add_host(sc.w, 0, {(c % nx) * pitch + jitter(rng), (c / nx) * pitch + jitter(rng)}, turn(rng), 0);
  sc.s.skin = kSkin;
  sc.s.lo = {-2.0 * reach, -2.0 * reach};
  sc.s.hi = {nx * pitch + 2.0 * reach, ny * pitch + 2.0 * reach};
  return sc;
}

// The hosts not flagged in `drop`, ascending: a removal that keeps the order.
std::vector<int32_t> kept_hosts(const std::vector<char>& drop) {
  std::vector<int32_t> kept;
  for (size_t i = 0; i < drop.size(); ++i)
    if (!drop[i]) kept.push_back(static_cast<int32_t>(i));
  return kept;
}

using PairSet = std::set<std::pair<int32_t, int32_t>>;

PairSet listed_pairs(const NeighborList& l) {
  PairSet out;
  for (size_t i = 0; i + 1 < l.row_begin.size(); ++i)
    for (int32_t k = l.row_begin[i]; k < l.row_begin[i + 1]; ++k)
      out.emplace(static_cast<int32_t>(i), l.partner[static_cast<size_t>(k)]);
  return out;
}

PairSet brute_force_pairs(const World& w, double skin) {
  const SubSpheres& b = w.subs;
  PairSet out;
  for (size_t a = 0; a < b.size(); ++a)
    for (size_t c = a + 1; c < b.size(); ++c) {
      if (b.host[a] == b.host[c]) continue;
      const double cut = b.radius[a] + b.radius[c] + skin;
      if (std::hypot(b.x[a] - b.x[c], b.y[a] - b.y[c]) < cut)
        out.emplace(static_cast<int32_t>(a), static_cast<int32_t>(c));
    }
  return out;
}

// A sub-sphere's identity across renumberings: its host's insertion id and its place in
// the host's decoration.
int64_t identity(const World& w, int32_t m) {
  const int32_t i = w.subs.host[static_cast<size_t>(m)];
  return int64_t{w.hosts.id[static_cast<size_t>(i)]} * 1000 + (m - w.hosts.sub_begin[static_cast<size_t>(i)]);
}

// A distinct spring value per pair of identities, the same whichever side is first: the
// scalar spring along t = perp(n) does not change when the pair's sides swap (n, t and
// v_rel all flip, v_t = v_rel.t does not).
double spring_of(const World& w, int32_t a, int32_t b) {
  const int64_t p = std::min(identity(w, a), identity(w, b)), q = std::max(identity(w, a), identity(w, b));
  return static_cast<double>(p * 1000003 + q) * 1e-12;
}

TEST(NeighborList, HoldsExactlyThePairsWithinCutoffOfDifferentHosts) {
  Scene sc = jittered_hexagons(12, 10, 7);
  NeighborList none, list;
  build_neighbor_list(sc.w, sc.s, none, list);
  const PairSet expected = brute_force_pairs(sc.w, kSkin);
  ASSERT_GT(expected.size(), 500u) << "the scene should interlock its hosts";
  EXPECT_EQ(listed_pairs(list), expected);
  // The transpose lists each pair once, at its partner.
  ASSERT_EQ(list.col_pair.size(), list.partner.size());
  for (size_t j = 0; j + 1 < list.col_begin.size(); ++j)
    for (int32_t k = list.col_begin[j]; k < list.col_begin[j + 1]; ++k)
      EXPECT_EQ(list.partner[static_cast<size_t>(list.col_pair[static_cast<size_t>(k)])], static_cast<int32_t>(j));
}

// The work the threads split by (work_split.hpp): per host, its listed sub-spheres, its
// pairs on either side and its walls, with 3 more for a pair of its rows whose spring is
// set (it touched) and 1 more for such a pair on the j side.
TEST(NeighborList, HostWorkCountsThePairsEachHostVisitsAndTheirTouches) {
  Scene sc = jittered_hexagons(12, 10, 11);
  NeighborList none, list;
  build_neighbor_list(sc.w, sc.s, none, list);
  for (size_t k = 0; k < list.history.size(); k += 3) list.history[k] = 1e-9;
  index_listed_subspheres(sc.w.hosts, list);
  const Hosts& h = sc.w.hosts;
  ASSERT_EQ(list.host_work.prefix.size(), h.size() + 1);
  EXPECT_EQ(list.host_work.prefix[0], 0);
  for (size_t i = 0; i < h.size(); ++i) {
    int64_t expected = 2;
    for (int32_t m = h.sub_begin[i]; m < h.sub_begin[i] + h.sub_count[i]; ++m) {
      const size_t sm = static_cast<size_t>(m);
      const int32_t walls = list.wall_begin[sm + 1] - list.wall_begin[sm];
      expected += walls + (list.row_begin[sm + 1] > list.row_begin[sm] || walls > 0 ? 1 : 0);
      const size_t row0 = static_cast<size_t>(list.row_begin[sm]), row1 = static_cast<size_t>(list.row_begin[sm + 1]);
      for (size_t k = 0; k < list.partner.size(); ++k) {
        const bool row = k >= row0 && k < row1;
        const bool col = list.partner[k] == m;
        const bool touched = k % 3 == 0;
        if (row) expected += touched ? 4 : 1;
        if (col) expected += touched ? 2 : 1;
      }
    }
    EXPECT_EQ(list.host_work.prefix[i + 1] - list.host_work.prefix[i], expected) << "host " << i;
  }
}

// The pairs of sub-spheres of different hosts that touch now (r_a + r_b).
PairSet touching_pairs(const World& w) { return brute_force_pairs(w, 0.0); }

// Moves host i by d and turns it by dphi, its sub-spheres with it.
void move_host(World& w, size_t i, Vec2 d, double dphi) {
  w.hosts.x[i] += d.x;
  w.hosts.y[i] += d.y;
  w.hosts.angle[i] += dphi;
  place_subspheres_rigidly(w, i, i + 1);
}

// The staleness is the most an unlisted gap may have closed over the skin: a bed that
// moves as a whole closes none but its wall gaps (by one displacement), two hosts that
// part close no more than the spread of the displacements, a turn by reach dphi closes
// the gaps on each side.
TEST(ListStaleness, MeasuresTheMostAnUnlistedGapMayHaveClosed) {
  Scene sc = jittered_hexagons(6, 5, 3);
  NeighborList none, list;
  build_neighbor_list(sc.w, sc.s, none, list);
  EXPECT_EQ(list_staleness(sc.w, list), 0.0);
  for (size_t i = 0; i < sc.w.hosts.size(); ++i) move_host(sc.w, i, {0.2 * kSkin, 0.0}, 0.0);
  EXPECT_NEAR(list_staleness(sc.w, list), 0.2, 1e-12) << "a common translation closes only the wall gaps";
  move_host(sc.w, 0, {0.3 * kSkin, 0.0}, 0.0);
  move_host(sc.w, 1, {-0.3 * kSkin, 0.0}, 0.0);
  EXPECT_NEAR(list_staleness(sc.w, list), 0.6, 1e-12) << "the spread 0.6 skin, not twice the worst 0.5 skin";
  move_host(sc.w, 2, {}, 0.1 * kSkin / sc.w.hosts.reach[2]);
  EXPECT_NEAR(list_staleness(sc.w, list), 0.8, 1e-12) << "and a turn of 0.1 skin at each side of a pair";
  EXPECT_NEAR(list_staleness(sc.w, list, 0.05 * kSkin), 0.9, 1e-12) << "and sub-spheres off their anchors";
  add_host(sc.w, 0, {0.0, 0.0}, 0.0, 0);
  EXPECT_EQ(list_staleness(sc.w, list), HUGE_VAL) << "a list of another host count";
}

// The rebuild rule never misses a contact: columns of hosts that close on each other
// (alternate columns move left and right) with random turns, a little at a time; while
// the staleness is at most 1, every pair that touches is listed. A rule that allowed the
// gaps to close by more than the skin (one displacement for a pair) lets pairs touch
// unlisted here.
TEST(ListStaleness, NoPairTouchesUnlistedWhileAtMostOne) {
  Scene sc = jittered_hexagons(8, 6, 5);
  const double pitch = 1.85 * sc.w.shapes[0].decoration.max_reach;
  std::vector<double> vx;
  for (double x : sc.w.hosts.x)
    vx.push_back(static_cast<long>(std::lround(x / pitch)) % 2 ? 0.02 * kSkin : -0.02 * kSkin);
  std::mt19937 rng(17);
  std::normal_distribution<double> turn(0.0, 0.01 * kSkin);
  NeighborList none, list;
  build_neighbor_list(sc.w, sc.s, none, list);
  int checked = 0, rebuilds = 0;
  for (int step = 0; step < 300; ++step) {
    for (size_t i = 0; i < sc.w.hosts.size(); ++i) move_host(sc.w, i, {vx[i], 0.0}, turn(rng) / sc.w.hosts.reach[i]);
    if (list_staleness(sc.w, list) > 1.0) {
      NeighborList next;
      build_neighbor_list(sc.w, sc.s, list, next);
      list = std::move(next);
      ++rebuilds;
      continue;
    }
    const PairSet listed = listed_pairs(list);
    for (const auto& p : touching_pairs(sc.w)) ASSERT_TRUE(listed.count(p)) << "step " << step;
    ++checked;
  }
  EXPECT_GT(rebuilds, 5);
  EXPECT_GT(checked, 200);
}

TEST(SpatialOrder, KeepsEachUndroppedHostOnceAndGroupsNeighboursInMemory) {
  Scene sc = jittered_hexagons(12, 10, 3);
  std::vector<char> drop(sc.w.hosts.size(), 0);
  for (size_t i = 0; i < drop.size(); i += 7) drop[i] = 1;
  const double cell = 2.0 * sc.w.shapes[0].decoration.max_reach;
  const std::vector<int32_t> order = spatial_order(sc.w.hosts, sc.s, cell, drop);
  std::vector<int32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, kept_hosts(drop));

  // Mean |index difference| over touching host pairs: shuffled insertion gives about a
  // third of the host count; a Z-curve keeps most neighbours within a few rows of cells.
  auto mean_index_gap = [&](const World& w) {
    NeighborList none, l;
    build_neighbor_list(w, sc.s, none, l);
    double sum = 0.0;
    for (const auto& [a, b] : listed_pairs(l))
      sum += std::abs(w.subs.host[static_cast<size_t>(a)] - w.subs.host[static_cast<size_t>(b)]);
    return sum / static_cast<double>(l.partner.size());
  };
  const double before = mean_index_gap(sc.w);
  std::vector<int32_t> sub_map;
  reorder_hosts(sc.w, spatial_order(sc.w.hosts, sc.s, cell), sub_map);
  const double after = mean_index_gap(sc.w);
  std::printf("  mean host-index gap of listed pairs: shuffled %.1f, sorted %.1f\n", before, after);
  EXPECT_LT(after, 0.25 * before);
}

TEST(ReorderHosts, MovesEachHostWithItsSubSpheresContiguous) {
  Scene sc = jittered_hexagons(6, 5, 11);
  const World before = sc.w;
  const std::vector<int32_t> order = {4, 0, 17, 3, 29};
  std::vector<int32_t> sub_map;
  reorder_hosts(sc.w, order, sub_map);
  ASSERT_EQ(sc.w.hosts.size(), order.size());
  int32_t next = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t i = static_cast<size_t>(order[k]);
    EXPECT_EQ(sc.w.hosts.id[k], before.hosts.id[i]);
    EXPECT_EQ(sc.w.hosts.x[k], before.hosts.x[i]);
    EXPECT_EQ(sc.w.hosts.sub_begin[k], next);
    ASSERT_EQ(sc.w.hosts.sub_count[k], before.hosts.sub_count[i]);
    for (int32_t q = 0; q < sc.w.hosts.sub_count[k]; ++q) {
      const size_t m_old = static_cast<size_t>(before.hosts.sub_begin[i] + q), m_new = static_cast<size_t>(next + q);
      EXPECT_EQ(sub_map[m_old], static_cast<int32_t>(m_new));
      EXPECT_EQ(sc.w.subs.x[m_new], before.subs.x[m_old]);
      EXPECT_EQ(sc.w.subs.ox[m_new], before.subs.ox[m_old]);
      EXPECT_EQ(sc.w.subs.host[m_new], static_cast<int32_t>(k));
    }
    next += sc.w.hosts.sub_count[k];
  }
  EXPECT_EQ(static_cast<size_t>(next), sc.w.subs.size());
  EXPECT_EQ(std::count(sub_map.begin(), sub_map.end(), -1), static_cast<long>(before.subs.size() - sc.w.subs.size()));
}

// Springs through a removal (order kept), then a re-sort (any permutation, pairs may
// swap sides), then both at once: every surviving pair keeps its own spring.
TEST(NeighborList, SpringsFollowTheirPairsThroughRemovalAndReSort) {
  Scene sc = jittered_hexagons(12, 10, 5);
  NeighborList none, list, next;
  build_neighbor_list(sc.w, sc.s, none, list);
  for (size_t i = 0; i + 1 < list.row_begin.size(); ++i)
    for (int32_t k = list.row_begin[i]; k < list.row_begin[i + 1]; ++k)
      list.history[static_cast<size_t>(k)] =
          spring_of(sc.w, static_cast<int32_t>(i), list.partner[static_cast<size_t>(k)]);

  const double cell = 2.0 * sc.w.shapes[0].decoration.max_reach;
  auto check = [&](const char* what) {
    size_t carried = 0;
    for (size_t i = 0; i + 1 < list.row_begin.size(); ++i)
      for (int32_t k = list.row_begin[i]; k < list.row_begin[i + 1]; ++k) {
        const double want = spring_of(sc.w, static_cast<int32_t>(i), list.partner[static_cast<size_t>(k)]);
        EXPECT_EQ(list.history[static_cast<size_t>(k)], want)
            << what << ": pair " << i << "-" << list.partner[static_cast<size_t>(k)];
        carried += list.history[static_cast<size_t>(k)] == want;
      }
    EXPECT_EQ(listed_pairs(list), brute_force_pairs(sc.w, kSkin)) << what;
    return carried;
  };
  auto renumber = [&](const std::vector<int32_t>& order) {
    std::vector<int32_t> sub_map;
    reorder_hosts(sc.w, order, sub_map);
    build_neighbor_list(sc.w, sc.s, list, next, &sub_map);
    std::swap(list, next);
  };

  std::vector<char> drop(sc.w.hosts.size(), 0);
  for (size_t i = 0; i < drop.size(); i += 5) drop[i] = 1;
  renumber(kept_hosts(drop));
  EXPECT_GT(check("removal"), 300u);

  renumber(spatial_order(sc.w.hosts, sc.s, cell));
  EXPECT_GT(check("re-sort"), 300u);

  std::vector<char> drop2(sc.w.hosts.size(), 0);
  for (size_t i = 3; i < drop2.size(); i += 9) drop2[i] = 1;
  std::vector<int32_t> reversed = spatial_order(sc.w.hosts, sc.s, cell, drop2);
  std::reverse(reversed.begin(), reversed.end());  // every pair swaps sides
  renumber(reversed);
  EXPECT_GT(check("removal and reversal"), 300u);
}

}  // namespace
}  // namespace sipdem
