#pragma once
// Broad phase: a cell list over hosts feeding a Verlet list of sub-sphere pairs with a skin.
//
// Pairs are stored as a half list in CSR form: row i holds the partners j > i (sorted)
// whose centres were within r_i + r_j + skin at the last build, excluding pairs within
// one host (a host never collides with itself). The list stays valid until some unlisted
// pair may have closed its gap by the skin since the build, which `list_staleness` measures.
//
// Tangential contact history lives in arrays parallel to the pair list (one scalar per
// pair, see contact_law.hpp), so a step reads it by pair index with no lookup. A rebuild
// carries every history over by a binary search of the old (sorted) row per new pair,
// the same result for any thread count. When hosts are removed or re-sorted, `sub_map`
// (old -> new sub-sphere index, any permutation) lets the search follow the renumbering.
//
// Spheropolygon hosts (one proxy sub-sphere each, so a pair is a host pair) keep, with
// `manifold_history` set, up to two springs per pair instead, one per contact of the
// pair's manifold keyed by its feature pair, carried over by the same search; where a
// shape has several convex pieces, pairs also keep PieceHistory records.
//
// The transpose (for each sub-sphere, the pairs in which it is the j side) is built with
// the list, so forces can be gathered per sub-sphere in a fixed order: the sum, and so
// the trajectory, is bitwise the same for any number of threads.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sipdem/neighbor/work_split.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

struct NeighborSettings {
  double skin = 1e-4;  // m, added to the contact distance
  Vec2 lo, hi;         // box of the cell grid; sub-spheres outside are clamped to its rim
  bool manifold_history = false;  // pairs keep ManifoldHistory records (spheropolygons)
};

// The tangential springs of one spheropolygon host pair or host-wall pair: one per
// contact of its manifold (at most two), keyed by the contact's feature pair (-1: none).
struct ManifoldHistory {
  int32_t feature[2] = {-1, -1};
  double xi[2] = {0.0, 0.0};  // m
  // The pair's separating axis at its last collision (collide_spheropolygons), a cache that
  // speeds the next one and changes no result: not checkpointed.
  int32_t axis = -1;
};

// The tangential springs of a pair in which a host has several convex pieces
// (spheropolygon.hpp): one per contact of each piece pair's manifold, keyed by
// piece_spring_key (-1: none). A pair keeps at most kPieceSprings; a contact beyond them
// starts each step with a zero spring.
inline constexpr int kPieceSprings = 8;
struct PieceHistory {
  int32_t key[kPieceSprings] = {-1, -1, -1, -1, -1, -1, -1, -1};
  double xi[kPieceSprings] = {};  // m
};
// The key of a manifold point of A's piece pa and B's piece pb (pieces < 64; a wall is B's
// piece 0): the feature in bits 0-17 (spheropolygon.hpp), pb in bits 18-23, pa in 24-29.
constexpr int32_t piece_spring_key(int32_t pa, int32_t pb, int32_t feature) { return (pa << 24) | (pb << 18) | feature; }

struct NeighborList {
  std::vector<int32_t> row_begin;   // size n_sub + 1
  std::vector<int32_t> partner;     // j of each pair (j > i)
  std::vector<double> history;      // tangential spring xi of each pair, m
  std::vector<int32_t> col_begin;   // size n_sub + 1: transpose, pairs where the sub-sphere is j
  std::vector<int32_t> col_pair;
  std::vector<int32_t> wall_begin;  // size n_sub + 1: walls near each sub-sphere
  std::vector<int32_t> wall;        // wall index
  std::vector<double> wall_history; // tangential spring of each sub-sphere-wall pair, m
  // with manifold_history: one record per pair and per wall pair (else empty)
  std::vector<ManifoldHistory> manifold_history, wall_manifold_history;
  // with manifold_history and a shape of several pieces: one record per pair and per wall
  // pair (else empty)
  std::vector<PieceHistory> piece_history, wall_piece_history;
  // The listed sub-spheres, those with a row of pairs (as the i side) or a wall, by host:
  // the ones the contact stage visits.
  std::vector<int32_t> listed_sub_begin;  // size n_host + 1: each host's range of listed_sub
  std::vector<int32_t> listed_sub;        // sub-sphere indices, ascending
  // The work of each host in a step, as prefix sums over hosts: its listed sub-spheres,
  // their pairs as the i side and their walls (the contact stage), its pairs as the j side
  // (the gather), more for those that touched at the last step; and each thread's share,
  // which the contact stage and the gather adapt. Every host loop of a step takes its
  // ranges from it (work_split.hpp).
  HostWork host_work;
  std::vector<double> x_ref, y_ref, angle_ref;  // host poses at the build
  // With manifold_history, a cache that changes no result (reset_clearances): each host's
  // travel since the build, a bound on how far any point of its core has moved
  // (kick_drift_hosts), and for each pair and wall pair the travel, of both hosts, below
  // which it stays apart (compute_spheropolygon_forces).
  std::vector<double> host_travel, pair_clearance, wall_clearance;  // m
  double skin = 0.0;
  double deviation_ref = 0.0;       // largest |dzeta| at the build (siphpm), m
  int64_t builds = 0;

  size_t pair_count() const { return partner.size(); }
};

// Builds `out` for the current positions, carrying the contact histories over from
// `old` (the previous list; `out`'s storage is reused). If `sub_map` is given, `old` used
// old sub-sphere numbers and sub_map[old] is the new number (-1: removed).
void build_neighbor_list(const World& w, const NeighborSettings& s, const NeighborList& old, NeighborList& out,
                         const std::vector<int32_t>* sub_map = nullptr);

// Fills listed_sub_begin and listed_sub from the rows and wall lists: the sub-spheres the
// contact stage visits, those with a row of pairs or a wall (one that is only ever the
// j side gets its share through the gather); then host_work. Part of every build;
// derived, so a checkpoint does not store it.
void index_listed_subspheres(const Hosts& h, NeighborList& list);

// With s.manifold_history, every host's travel and every pair's clearance set to zero, so
// that each pair is collided at the next contact stage (else all empty). Part of every
// build; a checkpoint does not store them.
void reset_clearances(const NeighborSettings& s, size_t hosts, NeighborList& list);

// How far the hosts have moved since the list's build, gathered host by host (`add`) and
// over threads (`merge`; min and max, so exact in any order). A slaved sub-sphere moves by
// dX + a turn of at most reach |dphi| (a rotation by dphi moves a point at lever s by
// 2 |s| sin(dphi/2) <= |s| dphi).
struct HostDisplacement {
  double worst = 0.0;     // largest |dX| + turn
  double turn_max = 0.0;  // largest turn
  double lo_x = HUGE_VAL, hi_x = -HUGE_VAL, lo_y = HUGE_VAL, hi_y = -HUGE_VAL;  // box of the dX
  bool poses_listed = true;  // false: the list has another host count, so a rebuild is due

  void add(const Hosts& h, const NeighborList& list, size_t i);  // callers check the list has these hosts
  void merge(const HostDisplacement& o);
  // How far the list is towards a rebuild: the most that the gap of any unlisted pair may
  // have closed, over the skin (0 just after a build; above 1, a pair may have come within
  // reach unlisted, so a rebuild is due). Sub-spheres of hosts A and B close theirs by at
  // most |dX_A - dX_B| + both turns: over all pairs, twice the worst displacement or the
  // box's diagonal plus twice the largest turn, whichever is less. A wall closes its gap by
  // one displacement. Sub-spheres that deviate from their anchors (siphpm) add at most
  // `deviation` (the largest |dzeta| now) plus the largest at the build, each.
  double staleness(const NeighborList& list, double deviation) const;
};

// Inline: the opening kick's pass over the hosts (host_integration.hpp) calls it for each.
inline void HostDisplacement::add(const Hosts& h, const NeighborList& list, size_t i) {
  const double dx = h.x[i] - list.x_ref[i], dy = h.y[i] - list.y_ref[i];
  const double turn = h.reach[i] * std::abs(h.angle[i] - list.angle_ref[i]);
  worst = std::max(worst, std::sqrt(dx * dx + dy * dy) + turn);
  turn_max = std::max(turn_max, turn);
  lo_x = std::min(lo_x, dx);
  hi_x = std::max(hi_x, dx);
  lo_y = std::min(lo_y, dy);
  hi_y = std::max(hi_y, dy);
}

// `reduction(merge : HostDisplacement)` in a host loop gathers each thread's hosts.
#pragma omp declare reduction(merge : HostDisplacement : omp_out.merge(omp_in))

// HostDisplacement over all hosts, then its staleness.
double list_staleness(const World& w, const NeighborList& list, double deviation = 0.0);

// Distance from point p to the segment [a, b], and the closest point.
Vec2 closest_point_on_segment(Vec2 p, Vec2 a, Vec2 b);

}  // namespace sipdem
