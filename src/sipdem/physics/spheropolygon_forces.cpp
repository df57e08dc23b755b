#include "sipdem/physics/spheropolygon_forces.hpp"

#include <algorithm>
#include <cmath>

#include "sipdem/geometry/convex_pieces.hpp"
#include "sipdem/geometry/packed_vec2.hpp"
#include "sipdem/geometry/spheropolygon.hpp"
#include "sipdem/neighbor/work_split.hpp"
#include "sipdem/physics/contact_law.hpp"

namespace sipdem {

namespace {

// Where each host's pieces and their vertices lie in `out`, and each piece's bounding disc
// radius: these depend on the host shapes only.
void lay_out_cores(const World& w, WorldCores& out) {
  const Hosts& h = w.hosts;
  const size_t n = h.size();
  out.layout_shape = h.shape;
  out.piece_begin.resize(n + 1);
  int32_t pieces = 0;
  for (size_t i = 0; i < n; ++i) {
    out.piece_begin[i] = pieces;
    pieces += static_cast<int32_t>(w.shapes[static_cast<size_t>(h.shape[i])].spheropolygon.piece_count());
  }
  out.piece_begin[n] = pieces;
  const size_t np = static_cast<size_t>(pieces);
  out.begin.resize(np + 1);
  out.placed.resize(np);
  out.centre.resize(np);
  out.reach.resize(np);
  int32_t next = 0;
  for (size_t i = 0; i < n; ++i) {
    const Spheropolygon& sp = w.shapes[static_cast<size_t>(h.shape[i])].spheropolygon;
    const size_t p0 = static_cast<size_t>(out.piece_begin[i]);
    if (sp.piece_begin.empty()) {
      out.begin[p0] = next;
      out.reach[p0] = h.reach[i];
      next += static_cast<int32_t>(sp.core.size());
      continue;
    }
    for (size_t q = 0; q + 1 < sp.piece_begin.size(); ++q) {
      out.begin[p0 + q] = next + sp.piece_begin[q];
      out.reach[p0 + q] = sp.piece_reach[q];
    }
    next += sp.piece_begin.back();
  }
  out.begin[np] = next;
  out.vertex.resize(static_cast<size_t>(next));
  out.normal.resize(static_cast<size_t>(next));
  const bool outline = has_piece_shapes(w);
  out.outline.resize(outline ? static_cast<size_t>(next) : 0);
  out.side_in.resize(out.outline.size());
  out.side_out.resize(out.outline.size());
}

}  // namespace

void place_cores(const World& w, const HostRotations& rot, WorldCores& out) {
  const Hosts& h = w.hosts;
  const bool laid_out =
      out.piece_begin.size() == h.size() + 1 && out.layout_shape == h.shape && out.placed.size() == out.reach.size();
  if (!laid_out) lay_out_cores(w, out);
  const bool outline = !out.outline.empty();
  const long nl = static_cast<long>(h.size());
#pragma omp parallel for schedule(static)
  for (long il = 0; il < nl; ++il) {
    const size_t i = static_cast<size_t>(il);
    // the pose in locals: the stores below could alias the arrays it is read from
    const Vec2 X{h.x[i], h.y[i]};
    const double c = rot.cos[i], s = rot.sin[i];
    const Spheropolygon& sp = w.shapes[static_cast<size_t>(h.shape[i])].spheropolygon;
    const size_t p0 = static_cast<size_t>(out.piece_begin[i]);
    const bool whole = sp.piece_begin.empty();
    const Vec2* body = whole ? sp.core.data() : sp.piece_vertex.data();
    const int count = whole ? static_cast<int>(sp.core.size()) : sp.piece_begin.back();
    const size_t first = static_cast<size_t>(out.begin[p0]);
    // X + R v and R n in both lanes at once (packed_vec2.hpp: the bits of the Vec2 form), with
    // the sum of vertex_mean; a core has an edge from each vertex, or none (a point)
    Vec2* v = out.vertex.data() + first;
    const Vec2* body_normal = whole ? sp.normal.data() : sp.piece_normal.data();
    const int edges = whole ? static_cast<int>(sp.normal.size()) : count;
    Vec2* normal = out.normal.data() + first;
    const PackedVec2 X_packed = packed(X);
    PackedVec2 sum = splat(0.0);
    for (int k = 0; k < count; ++k) {
      const PackedVec2 world_vertex = X_packed + rotated(packed(body[k]), c, s);
      store(v[k], world_vertex);
      sum += world_vertex;
      if (k < edges) store(normal[k], rotated(packed(body_normal[k]), c, s));
    }
    if (whole) {
      out.centre[p0] = X;
      out.placed[p0] = PlacedCore{v, normal, count, sp.rounding, sp.inradius, vec2(sum * (1.0 / count))};
      if (!outline) continue;
      for (int k = 0; k < count; ++k) {  // a convex core is all outline, each vertex its own
        out.outline[first + static_cast<size_t>(k)] = kOutlineSide | kOwnedVertex;
        out.side_in[first + static_cast<size_t>(k)] = edges > 0 ? normal[k == 0 ? edges - 1 : k - 1] : Vec2{};
        out.side_out[first + static_cast<size_t>(k)] = edges > 0 ? normal[k] : Vec2{};
      }
      continue;
    }
    const int32_t core_n = static_cast<int32_t>(sp.core.size());
    for (size_t q = 0; q + 1 < sp.piece_begin.size(); ++q) {
      const int32_t b = sp.piece_begin[q], e = sp.piece_begin[q + 1];
      out.centre[p0 + q] = X + rotate(sp.piece_centre[q], c, s);
      out.placed[p0 + q] =
          PlacedCore{v + b, normal + b, e - b, sp.rounding, sp.piece_inradius[q], vertex_mean(v + b, e - b)};
      for (int32_t k = b; k < e; ++k) {
        const int32_t cv = sp.piece_core_vertex[static_cast<size_t>(k)];
        const int32_t cn = sp.piece_core_vertex[static_cast<size_t>(k + 1 < e ? k + 1 : b)];
        const size_t at = first + static_cast<size_t>(k);
        out.outline[at] = static_cast<uint8_t>((is_outline_side(cv, cn, core_n) ? kOutlineSide : 0) |
                                               (sp.vertex_owner[static_cast<size_t>(cv)] == static_cast<int32_t>(q) ? kOwnedVertex : 0));
        out.side_in[at] = rotate(sp.normal[static_cast<size_t>(cv == 0 ? core_n - 1 : cv - 1)], c, s);
        out.side_out[at] = rotate(sp.normal[static_cast<size_t>(cv)], c, s);
      }
    }
  }
}

bool outline_contact(const WorldCores& c, size_t p, bool on_a, int32_t feature, Vec2 outward) {
  const size_t b0 = static_cast<size_t>(c.begin[p]);
  const int n = c.begin[p + 1] - c.begin[p];
  const bool vertex_vertex = (feature & kVertexVertexFeatureBit) != 0;
  int v = feature & 0xff;
  if (vertex_vertex) {
    if (on_a) v = (feature >> 8) & 0xff;
  } else if (((feature & kReferenceOnBBit) != 0) != on_a) {  // the reference edge is this piece's
    return (c.outline[b0 + static_cast<size_t>((feature >> 8) & 0xff)] & kOutlineSide) != 0;
  }
  const size_t g = b0 + static_cast<size_t>(v), prev = b0 + static_cast<size_t>(v == 0 ? n - 1 : v - 1);
  const Vec2 n_in = c.side_in[g], n_out = c.side_out[g];
  // inside the outline's normal cone at a convex vertex by more than `t` (rad)
  const auto inside = [&](double t) {
    return cross(n_in, n_out) > 0.0 && cross(n_in, outward) > t && cross(outward, n_out) > t;
  };
  constexpr double kConeTolerance = 1e-9;
  if (vertex_vertex) return inside(-kConeTolerance) && (c.outline[g] & kOwnedVertex) != 0;
  if (inside(kConeTolerance)) return (c.outline[g] & kOwnedVertex) != 0;
  const bool leaving = dot(outward, c.normal[g]) >= dot(outward, c.normal[prev]);
  return (c.outline[leaving ? g : prev] & kOutlineSide) != 0;
}

namespace {

// The part of the hosts' reach by which a pair's clearance falls short of its gap: a margin for
// the round-off of the poses, the placed cores and the travel (NeighborList::pair_clearance).
constexpr double kClearanceSlack = 1e-9;

// The spring of manifold point `feature` from the pair's record of the last step (zero
// for a contact that is new).
double spring_of(const ManifoldHistory& rec, int32_t feature) {
  for (int q = 0; q < 2; ++q)
    if (rec.feature[q] == feature) return rec.xi[q];
  return 0.0;
}

// A record's springs replaced by `next`'s, or cleared; its separating axis stays.
void keep_springs(ManifoldHistory& rec, const ManifoldHistory& next) {
  for (int q = 0; q < 2; ++q) rec.feature[q] = next.feature[q], rec.xi[q] = next.xi[q];
}
void forget_springs(ManifoldHistory& rec) { keep_springs(rec, ManifoldHistory{}); }

// The rigid-body velocity of host i at world point p: V_i + Omega_i x (p - X_i), both
// components at once (packed_vec2.hpp).
PackedVec2 host_velocity(const Hosts& h, size_t i, PackedVec2 p) {
  return packed(h.vx[i], h.vy[i]) + swapped(p - packed(h.x[i], h.y[i])) * perp_factor(h.omega[i]);
}

// What one manifold exerts on side A: the force and A's and B's torques about their
// centroids (B's from the reaction), with the updated record.
struct PairResult {
  Vec2 force;          // on A, N
  double torque_a = 0.0, torque_b = 0.0;  // N m
  ManifoldHistory rec;
};

// eq. 1-3 at each point of m (normal from B to A), with the dashpot eta / sqrt(points), points
// the host contact's count (m.count, or more for a concave host's pieces): A is host a; B is
// host b, or a wall (b < 0: it does not move).
[[gnu::always_inline]] inline PairResult manifold_forces(const Hosts& h, const Manifold& m, size_t a, long b,
                                                        double k_n, double k_t, double eta, double mu, double dt,
                                                        const ManifoldHistory& old, int points) {
  PairResult r;
  const double eta_n = points == 1 ? eta : eta / std::sqrt(static_cast<double>(points));
  const ContactCoefficients c{k_n, k_t, eta_n, eta_n, mu};
  const Vec2 Xa{h.x[a], h.y[a]};
  for (int q = 0; q < m.count; ++q) {
    const ManifoldPoint& p = m.points[q];
    PackedVec2 v_rel = host_velocity(h, a, packed(p.point));
    if (b >= 0) v_rel -= host_velocity(h, static_cast<size_t>(b), packed(p.point));
    double xi = spring_of(old, p.feature);
    const ContactForce f = contact_force(c, m.normal, p.overlap, vec2(v_rel), dt, xi);
    r.rec.feature[q] = p.feature;
    r.rec.xi[q] = xi;
    r.force += f.force;
    r.torque_a += cross(p.point - Xa, f.force);
    if (b >= 0) r.torque_b -= cross(p.point - Vec2{h.x[static_cast<size_t>(b)], h.y[static_cast<size_t>(b)]}, f.force);
  }
  return r;
}

// m without the points that are not contacts of the outlines (outline_contact) of A's
// piece piece_a and B's piece_b (-1: a side of one piece, all outline).
void keep_outline_points(const WorldCores& c, Manifold& m, long piece_a, long piece_b) {
  int kept = 0;
  for (int q = 0; q < m.count; ++q) {
    const int32_t f = m.points[q].feature;
    if ((piece_a < 0 || outline_contact(c, static_cast<size_t>(piece_a), true, f, m.normal * -1.0)) &&
        (piece_b < 0 || outline_contact(c, static_cast<size_t>(piece_b), false, f, m.normal)))
      m.points[kept++] = m.points[q];
  }
  m.count = kept;
}

// The springs of piece pair (pa, pb) from a pair's record, as a manifold's record.
ManifoldHistory piece_springs(const PieceHistory& rec, int32_t pa, int32_t pb) {
  ManifoldHistory out;
  int found = 0;
  const int32_t pair = piece_spring_key(pa, pb, 0);
  for (int q = 0; q < kPieceSprings && found < 2; ++q)
    if (rec.key[q] >= 0 && (rec.key[q] & ~0x3ffff) == pair) {
      out.feature[found] = rec.key[q] & 0x3ffff;
      out.xi[found++] = rec.xi[q];
    }
  return out;
}

// The forces of a host contact made of piece manifolds on hosts a and b (b < 0: a wall), with
// `points` the manifolds' points in all; `rec` takes the new springs.
PairResult piece_forces(const Hosts& h, const std::vector<PieceManifold>& found, int points, size_t a, long b,
                        double k_n, double k_t, double eta, double mu, double dt, PieceHistory& rec) {
  PairResult sum;
  PieceHistory next;
  int stored = 0;
  for (const PieceManifold& f : found) {
    const PairResult r = manifold_forces(h, f.m, a, b, k_n, k_t, eta, mu, dt, piece_springs(rec, f.pa, f.pb), points);
    sum.force += r.force;
    sum.torque_a += r.torque_a;
    sum.torque_b += r.torque_b;
    for (int q = 0; q < f.m.count && stored < kPieceSprings; ++q, ++stored) {
      next.key[stored] = piece_spring_key(f.pa, f.pb, r.rec.feature[q]);
      next.xi[stored] = r.rec.xi[q];
    }
  }
  rec = next;
  return sum;
}

}  // namespace

int host_manifolds(const WorldCores& c, size_t a, size_t b, std::vector<PieceManifold>& found, double* gap) {
  found.clear();
  const int32_t a0 = c.piece_begin[a], a1 = c.piece_begin[a + 1], b0 = c.piece_begin[b], b1 = c.piece_begin[b + 1];
  int points = 0;
  double least = HUGE_VAL;
  for (int32_t pa = a0; pa < a1; ++pa)
    for (int32_t pb = b0; pb < b1; ++pb) {
      const Vec2 d = c.centre[static_cast<size_t>(pa)] - c.centre[static_cast<size_t>(pb)];
      const double reach = c.reach[static_cast<size_t>(pa)] + c.reach[static_cast<size_t>(pb)];
      if (const double dd = dot(d, d); !(dd < reach * reach)) {
        least = std::min(least, std::sqrt(dd) - reach);
        continue;
      }
      Manifold m = collide_spheropolygons(placed_piece(c, static_cast<size_t>(pa)), placed_piece(c, static_cast<size_t>(pb)));
      least = std::min(least, m.count == 0 ? m.gap : 0.0);  // a piece pair that touches only on a diagonal: 0
      keep_outline_points(c, m, a1 - a0 > 1 ? pa : -1, b1 - b0 > 1 ? pb : -1);
      if (m.count == 0) continue;
      found.push_back({pa - a0, pb - b0, m});
      points += m.count;
    }
  if (gap) *gap = points == 0 ? least : 0.0;
  return points;
}

ContactStats compute_spheropolygon_forces(World& w, NeighborList& list, const WorldCores& cores,
                                          const ContactModel& model, double dt, double drag, double closing_half_dt,
                                          PairForces& out) {
  const size_t pairs = list.pair_count();
  out.fx.resize(pairs);
  out.fy.resize(pairs);
  out.t_host.resize(pairs);
  out.active.resize(pairs);
  const Hosts& h = w.hosts;
  const double two_zeta_sqrt_k = 2.0 * model.zeta * std::sqrt(model.k_n);
  const double two_zeta_wall_sqrt_k = 2.0 * model.zeta_wall * std::sqrt(model.k_n);
  const long n_hosts = static_cast<long>(h.size());
  const auto several_pieces = [&](size_t i) { return cores.piece_begin[i + 1] - cores.piece_begin[i] > 1; };
  // Each wall as a two-vertex core of its radius (0 for a segment), its edges facing either way
  // (core_edge_normals); a disc wall as a point core of its radius.
  const size_t n_walls = w.walls.size();
  std::vector<Vec2> wall_ends(2 * n_walls), wall_normals(2 * n_walls);
  std::vector<PlacedCore> wall_cores;
  wall_cores.reserve(n_walls);
  for (size_t k = 0; k < n_walls; ++k) {
    const Wall& wl = w.walls[k];
    Vec2* end = wall_ends.data() + 2 * k;
    Vec2* normal = wall_normals.data() + 2 * k;
    const bool disc = wl.a.x == wl.b.x && wl.a.y == wl.b.y;
    const Vec2 e = wl.b - wl.a;
    const Vec2 n = disc ? Vec2{} : Vec2{e.y, -e.x} * (1.0 / norm(e));
    end[0] = wl.a, end[1] = wl.b;
    normal[0] = n, normal[1] = -n;
    const int ends = disc ? 1 : 2;
    wall_cores.push_back({end, normal, ends, wl.radius, 0.0, vertex_mean(end, ends)});
  }

  int64_t contacts = 0, wall_contacts = 0;
  double max_overlap = 0.0;
  PassTimes times;
#pragma omp parallel reduction(+ : contacts, wall_contacts) reduction(max : max_overlap)
  {
    const double started = times.start();
    const HostRange range = thread_work_range(list.host_work, n_hosts);
    for (long il = range.begin; il < range.end; ++il) {
      const size_t hi = static_cast<size_t>(il);
      const size_t si = static_cast<size_t>(h.sub_begin[hi]);  // the proxy
      const Vec2 Xi{h.x[hi], h.y[hi]};
      const size_t piece_i = static_cast<size_t>(cores.piece_begin[hi]);
      const PlacedCore& core_i = placed_piece(cores, piece_i);
      const bool pieces_i = several_pieces(hi);
      thread_local std::vector<PieceManifold> found;
      Vec2 f_host;
      double t_host = 0.0;
      for (int32_t k = list.row_begin[si]; k < list.row_begin[si + 1]; ++k) {
        const size_t sk = static_cast<size_t>(k);
        const size_t hj = static_cast<size_t>(w.subs.host[static_cast<size_t>(list.partner[sk])]);
        // a pair found apart stays so while its hosts' travel is less than the gap it had
        const double travel = list.host_travel[hi] + list.host_travel[hj];
        if (travel < list.pair_clearance[sk]) {
          out.active[sk] = 0;
          continue;
        }
        ManifoldHistory& rec = list.manifold_history[sk];
        const Vec2 d = Xi - Vec2{h.x[hj], h.y[hj]};
        const double reach = h.reach[hi] + h.reach[hj];
        const bool i_is_a = h.id[hi] < h.id[hj];
        const size_t a = i_is_a ? hi : hj, b = i_is_a ? hj : hi;
        const bool pieces = pieces_i || several_pieces(hj);
        // the bounding discs first: most listed pairs are apart
        int points = 0;
        const Manifold m = [&] {  // the collision's result in place, not copied
          Manifold no_contact;  // no points; its gap as found
          if (const double dd = dot(d, d); !(dd < reach * reach)) {
            no_contact.gap = std::sqrt(dd) - reach;
            return no_contact;
          }
          if (pieces) {
            points = host_manifolds(cores, a, b, found, &no_contact.gap);
            return no_contact;
          }
          const PlacedCore& core_j = placed_piece(cores, static_cast<size_t>(cores.piece_begin[hj]));
          return i_is_a ? collide_spheropolygons(core_i, core_j, rec.axis)
                        : collide_spheropolygons(core_j, core_i, rec.axis);
        }();
        if (!pieces) points = m.count;
        if (points == 0) {
          list.pair_clearance[sk] = travel + m.gap - kClearanceSlack * reach;
          out.active[sk] = 0;
          if (pieces) {
            list.piece_history[sk] = PieceHistory{};
          } else if (rec.feature[0] != -1 || rec.feature[1] != -1) {
            forget_springs(rec);
          }
          continue;
        }
        contacts += points;
        // m_eff from the inverse masses, so a fixed host (inv_mass 0) acts as a wall
        const double eta = two_zeta_sqrt_k / std::sqrt(h.inv_mass[hi] + h.inv_mass[hj]);
        const double mu = pair_friction(model, w, hi, hj);
        if (pieces) {
          for (const PieceManifold& f : found)
            for (int q = 0; q < f.m.count; ++q) max_overlap = std::max(max_overlap, f.m.points[q].overlap);
        } else {
          for (int q = 0; q < m.count; ++q) max_overlap = std::max(max_overlap, m.points[q].overlap);
        }
        const PairResult r = pieces ? piece_forces(h, found, points, a, static_cast<long>(b), model.k_n, model.k_t,
                                                   eta, mu, dt, list.piece_history[sk])
                                    : manifold_forces(h, m, a, static_cast<long>(b), model.k_n, model.k_t, eta, mu,
                                                      dt, rec, m.count);
        if (!pieces) keep_springs(rec, r.rec);
        const Vec2 f_i = i_is_a ? r.force : r.force * -1.0;
        f_host += f_i;
        t_host += i_is_a ? r.torque_a : r.torque_b;
        out.active[sk] = f_i.x != 0.0 || f_i.y != 0.0;
        out.fx[sk] = -f_i.x;
        out.fy[sk] = -f_i.y;
        out.t_host[sk] = i_is_a ? r.torque_b : r.torque_a;
      }
      for (int32_t k = list.wall_begin[si]; k < list.wall_begin[si + 1]; ++k) {
        const size_t sk = static_cast<size_t>(k);
        const double travel = list.host_travel[hi];
        if (travel < list.wall_clearance[sk]) continue;
        const Wall& wl = w.walls[static_cast<size_t>(list.wall[sk])];
        ManifoldHistory& rec = list.wall_manifold_history[sk];
        int points = 0;
        const Manifold m = [&] {  // the collision's result in place, not copied
          Manifold no_contact;  // no points; its gap as found
          if (!wl.active) return no_contact;
          const PlacedCore& wall_core = wall_cores[static_cast<size_t>(list.wall[sk])];
          if (!pieces_i) return collide_spheropolygons(core_i, wall_core, rec.axis);
          found.clear();
          double least = HUGE_VAL;
          for (int32_t p = cores.piece_begin[hi]; p < cores.piece_begin[hi + 1]; ++p) {
            Manifold mp = collide_spheropolygons(placed_piece(cores, static_cast<size_t>(p)), wall_core);
            least = std::min(least, mp.count == 0 ? mp.gap : 0.0);
            keep_outline_points(cores, mp, p, -1);
            if (mp.count == 0) continue;
            found.push_back({p - cores.piece_begin[hi], 0, mp});
            points += mp.count;
          }
          no_contact.gap = points == 0 ? least : 0.0;
          return no_contact;
        }();
        if (!pieces_i) points = m.count;
        if (points == 0) {
          list.wall_clearance[sk] = travel + m.gap - kClearanceSlack * h.reach[hi];
          if (pieces_i) {
            list.wall_piece_history[sk] = PieceHistory{};
          } else if (rec.feature[0] != -1 || rec.feature[1] != -1) {
            forget_springs(rec);
          }
          continue;
        }
        wall_contacts += points;
        const double eta = two_zeta_wall_sqrt_k / std::sqrt(h.inv_mass[hi]);
        if (pieces_i) {
          for (const PieceManifold& f : found)
            for (int q = 0; q < f.m.count; ++q) max_overlap = std::max(max_overlap, f.m.points[q].overlap);
        } else {
          for (int q = 0; q < m.count; ++q) max_overlap = std::max(max_overlap, m.points[q].overlap);
        }
        const PairResult r = pieces_i ? piece_forces(h, found, points, hi, -1, model.k_n, model.k_t, eta, wl.friction,
                                                     dt, list.wall_piece_history[sk])
                                      : manifold_forces(h, m, hi, -1, model.k_n, model.k_t, eta, wl.friction, dt, rec,
                                                        m.count);
        if (!pieces_i) keep_springs(rec, r.rec);
        f_host += r.force;
        t_host += r.torque_a;
      }
      w.hosts.fx[hi] = f_host.x;
      w.hosts.fy[hi] = f_host.y;
      w.hosts.torque[hi] = t_host;
    }
    times.stop(started);
  }
  list.host_work.adapt(HostPass::contact, times, n_hosts);
  gather_slaved_reactions(w, list, out, drag, closing_half_dt);
  return {contacts, wall_contacts, max_overlap};
}

}  // namespace sipdem
