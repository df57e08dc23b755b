#include "sipdem/physics/spheropolygon_forces.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sipdem/geometry/spheropolygon.hpp"
#include "sipdem/physics/contact_law.hpp"

namespace sipdem {

void place_cores(const World& w, const HostRotations& rot, WorldCores& out) {
  const Hosts& h = w.hosts;
  const size_t n = h.size();
  out.begin.resize(n + 1);
  out.rounding.resize(n);
  out.inradius.resize(n);
  int32_t next = 0;
  for (size_t i = 0; i < n; ++i) {
    const Spheropolygon& sp = w.shapes[static_cast<size_t>(h.shape[i])].spheropolygon;
    out.begin[i] = next;
    out.rounding[i] = sp.rounding;
    out.inradius[i] = sp.inradius;
    next += static_cast<int32_t>(sp.core.size());
  }
  out.begin[n] = next;
  out.vertex.resize(static_cast<size_t>(next));
  out.normal.resize(static_cast<size_t>(next));
  const long nl = static_cast<long>(n);
#pragma omp parallel for schedule(static)
  for (long il = 0; il < nl; ++il) {
    const size_t i = static_cast<size_t>(il);
    // the pose in locals: the stores below could alias the arrays it is read from
    const Vec2 X{h.x[i], h.y[i]};
    const double c = rot.cos[i], s = rot.sin[i];
    const Spheropolygon& sp = w.shapes[static_cast<size_t>(h.shape[i])].spheropolygon;
    const Vec2* body = sp.core.data();
    const int count = static_cast<int>(sp.core.size());
    Vec2* v = out.vertex.data() + out.begin[i];
    for (int k = 0; k < count; ++k) v[k] = X + rotate(body[k], c, s);
    const Vec2* body_normal = sp.normal.data();
    const int edges = static_cast<int>(sp.normal.size());
    Vec2* normal = out.normal.data() + out.begin[i];
    for (int k = 0; k < edges; ++k) normal[k] = rotate(body_normal[k], c, s);
  }
}

namespace {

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

// The rigid-body velocity of host i at world point p: V_i + Omega_i x (p - X_i).
Vec2 host_velocity(const Hosts& h, size_t i, Vec2 p) {
  return Vec2{h.vx[i], h.vy[i]} + cross(h.omega[i], p - Vec2{h.x[i], h.y[i]});
}

// What one manifold exerts on side A: the force and A's and B's torques about their
// centroids (B's from the reaction), with the updated record.
struct PairResult {
  Vec2 force;          // on A, N
  double torque_a = 0.0, torque_b = 0.0;  // N m
  ManifoldHistory rec;
};

// eq. 1-3 at each point of m (normal from B to A), with the dashpot eta / sqrt(count):
// A is host a; B is host b, or a wall (b < 0: it does not move).
PairResult manifold_forces(const Hosts& h, const Manifold& m, size_t a, long b, double k_n, double k_t, double eta,
                           double mu, double dt, const ManifoldHistory& old) {
  PairResult r;
  const double eta_n = m.count == 2 ? eta / std::numbers::sqrt2 : eta;  // sqrt2 is sqrt(2.0) rounded
  const ContactCoefficients c{k_n, k_t, eta_n, eta_n, mu};
  const Vec2 Xa{h.x[a], h.y[a]};
  for (int q = 0; q < m.count; ++q) {
    const ManifoldPoint& p = m.points[q];
    Vec2 v_rel = host_velocity(h, a, p.point);
    if (b >= 0) v_rel -= host_velocity(h, static_cast<size_t>(b), p.point);
    double xi = spring_of(old, p.feature);
    const ContactForce f = contact_force(c, m.normal, p.overlap, v_rel, dt, xi);
    r.rec.feature[q] = p.feature;
    r.rec.xi[q] = xi;
    r.force += f.force;
    r.torque_a += cross(p.point - Xa, f.force);
    if (b >= 0) r.torque_b -= cross(p.point - Vec2{h.x[static_cast<size_t>(b)], h.y[static_cast<size_t>(b)]}, f.force);
  }
  return r;
}

}  // namespace

ContactStats compute_spheropolygon_forces(World& w, NeighborList& list, const WorldCores& cores,
                                          const ContactModel& model, double dt, double drag, PairForces& out) {
  const size_t pairs = list.pair_count();
  out.fx.resize(pairs);
  out.fy.resize(pairs);
  out.t_host.resize(pairs);
  out.active.resize(pairs);
  const Hosts& h = w.hosts;
  const double two_zeta_sqrt_k = 2.0 * model.zeta * std::sqrt(model.k_n);
  const double two_zeta_wall_sqrt_k = 2.0 * model.zeta_wall * std::sqrt(model.k_n);
  const long n_hosts = static_cast<long>(h.size());

  int64_t contacts = 0, wall_contacts = 0;
  double max_overlap = 0.0;
#pragma omp parallel for schedule(static, 16) reduction(+ : contacts, wall_contacts) reduction(max : max_overlap)
  for (long il = 0; il < n_hosts; ++il) {
    const size_t hi = static_cast<size_t>(il);
    const size_t si = static_cast<size_t>(h.sub_begin[hi]);  // the proxy
    const Vec2 Xi{h.x[hi], h.y[hi]};
    const PlacedCore core_i = placed_core(cores, hi);
    Vec2 f_host;
    double t_host = 0.0;
    for (int32_t k = list.row_begin[si]; k < list.row_begin[si + 1]; ++k) {
      const size_t sk = static_cast<size_t>(k);
      const size_t hj = static_cast<size_t>(w.subs.host[static_cast<size_t>(list.partner[sk])]);
      ManifoldHistory& rec = list.manifold_history[sk];
      const Vec2 d = Xi - Vec2{h.x[hj], h.y[hj]};
      const double reach = h.reach[hi] + h.reach[hj];
      // the bounding discs first: most listed pairs are apart
      Manifold m;
      const bool i_is_a = h.id[hi] < h.id[hj];
      if (dot(d, d) < reach * reach) {
        const PlacedCore core_j = placed_core(cores, hj);
        m = i_is_a ? collide_spheropolygons(core_i, core_j, rec.axis) : collide_spheropolygons(core_j, core_i, rec.axis);
      }
      if (m.count == 0) {
        out.active[sk] = 0;
        if (rec.feature[0] != -1 || rec.feature[1] != -1) forget_springs(rec);
        continue;
      }
      contacts += m.count;
      for (int q = 0; q < m.count; ++q) max_overlap = std::max(max_overlap, m.points[q].overlap);
      // m_eff from the inverse masses, so a fixed host (inv_mass 0) acts as a wall
      const double eta = two_zeta_sqrt_k / std::sqrt(h.inv_mass[hi] + h.inv_mass[hj]);
      const size_t a = i_is_a ? hi : hj, b = i_is_a ? hj : hi;
      const PairResult r =
          manifold_forces(h, m, a, static_cast<long>(b), model.k_n, model.k_t, eta, pair_friction(model, w, hi, hj), dt, rec);
      keep_springs(rec, r.rec);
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
      const Wall& wl = w.walls[static_cast<size_t>(list.wall[sk])];
      ManifoldHistory& rec = list.wall_manifold_history[sk];
      Manifold m;
      if (wl.active) {
        // the wall as a two-vertex core of its radius (0 for a segment), its edges facing either
        // way (core_edge_normals)
        const Vec2 segment[2] = {wl.a, wl.b};
        const bool disc = wl.a.x == wl.b.x && wl.a.y == wl.b.y;  // a disc wall is a point core of its radius
        const Vec2 e = wl.b - wl.a;
        const Vec2 n = disc ? Vec2{} : Vec2{e.y, -e.x} * (1.0 / norm(e));
        const Vec2 wall_normal[2] = {n, -n};
        m = collide_spheropolygons(core_i, PlacedCore{segment, wall_normal, disc ? 1 : 2, wl.radius, 0.0}, rec.axis);
      }
      if (m.count == 0) {
        if (rec.feature[0] != -1 || rec.feature[1] != -1) forget_springs(rec);
        continue;
      }
      wall_contacts += m.count;
      for (int q = 0; q < m.count; ++q) max_overlap = std::max(max_overlap, m.points[q].overlap);
      const PairResult r =
          manifold_forces(h, m, hi, -1, model.k_n, model.k_t, two_zeta_wall_sqrt_k / std::sqrt(h.inv_mass[hi]),
                          wl.friction, dt, rec);
      keep_springs(rec, r.rec);
      f_host += r.force;
      t_host += r.torque_a;
    }
    w.hosts.fx[hi] = f_host.x;
    w.hosts.fy[hi] = f_host.y;
    w.hosts.torque[hi] = t_host;
  }
  gather_slaved_reactions(w, list, out, drag);
  return {contacts, wall_contacts, max_overlap};
}

}  // namespace sipdem
