#include "sipdem/physics/contact_forces.hpp"

#include <algorithm>
#include <cmath>

#include "sipdem/physics/contact_law.hpp"

namespace sipdem {

namespace {

// The pair and wall loops of one host's sub-spheres, then the host's own sums.
template <SubSphereMotion Motion>
void contact_stage(World& w, NeighborList& list, const ContactModel& model, double dt, PairForces& out) {
  constexpr bool free_subs = Motion == SubSphereMotion::free;
  SubSpheres& b = w.subs;
  Hosts& h = w.hosts;
  const double two_zeta_sqrt_k = 2.0 * model.zeta * std::sqrt(model.k_n);
  const double two_zeta_wall_sqrt_k = 2.0 * model.zeta_wall * std::sqrt(model.k_n);
  const long n_hosts = static_cast<long>(h.size());

#pragma omp parallel for schedule(static)
  for (long il = 0; il < n_hosts; ++il) {
    const size_t hi = static_cast<size_t>(il);
    const Vec2 Xi{h.x[hi], h.y[hi]};
    const Vec2 Vi{h.vx[hi], h.vy[hi]};
    const double om_i = h.omega[hi];
    const double mi = h.mass[hi];
    Vec2 f_host;
    double t_host = 0.0;
    const size_t m_end = static_cast<size_t>(h.sub_begin[hi] + h.sub_count[hi]);
    for (size_t si = static_cast<size_t>(h.sub_begin[hi]); si < m_end; ++si) {
      const Vec2 xi{b.x[si], b.y[si]};
      const Vec2 vi = free_subs ? Vec2{b.vx[si], b.vy[si]} : Vi + cross(om_i, xi - Xi);
      const double ri = b.radius[si];
      Vec2 f_sub;
      double t_sub = 0.0;
      int32_t touching = 0;
      for (int32_t k = list.row_begin[si]; k < list.row_begin[si + 1]; ++k) {
        const size_t sk = static_cast<size_t>(k);
        const size_t j = static_cast<size_t>(list.partner[sk]);
        const Vec2 xj{b.x[j], b.y[j]};
        const Vec2 d = xi - xj;
        const double rj = b.radius[j];
        const double rsum = ri + rj;
        const double dist2 = dot(d, d);
        if (dist2 >= rsum * rsum || dist2 == 0.0) {
          list.history[sk] = 0.0;
          out.fx[sk] = out.fy[sk] = out.t_host[sk] = 0.0;
          if constexpr (free_subs) out.t_sub[sk] = 0.0;
          continue;
        }
        const double dist = std::sqrt(dist2);
        const Vec2 nrm = d * (1.0 / dist);
        const double overlap = rsum - dist;
        const size_t hj = static_cast<size_t>(b.host[j]);
        const Vec2 Xj{h.x[hj], h.y[hj]};
        // Contact point at the middle of the overlap; levers from each sub-sphere centre.
        const Vec2 li = nrm * -(ri - 0.5 * overlap);
        const Vec2 lj = nrm * (rj - 0.5 * overlap);
        const double om_j = h.omega[hj];
        const Vec2 vj = free_subs ? Vec2{b.vx[j], b.vy[j]} : Vec2{h.vx[hj], h.vy[hj]} + cross(om_j, xj - Xj);
        const Vec2 v_rel = (vi + cross(om_i, li)) - (vj + cross(om_j, lj));
        const double mj = h.mass[hj];
        const double eta = two_zeta_sqrt_k * std::sqrt(mi * mj / (mi + mj));
        const ContactCoefficients c{model.k_n, model.k_t, eta, eta, model.mu};
        const ContactForce f = contact_force(c, nrm, overlap, v_rel, dt, list.history[sk]);
        const Vec2 point = xi + li;
        f_host += f.force;
        t_host += cross(point - Xi, f.force);
        out.fx[sk] = -f.force.x;
        out.fy[sk] = -f.force.y;
        out.t_host[sk] = cross(point - Xj, -f.force);
        if constexpr (free_subs) {
          f_sub += f.force;
          t_sub += cross(li, f.force);
          touching += f.normal > 0.0;
          out.t_sub[sk] = cross(lj, -f.force);
        }
      }
      for (int32_t k = list.wall_begin[si]; k < list.wall_begin[si + 1]; ++k) {
        const size_t sk = static_cast<size_t>(k);
        const Wall& wl = w.walls[static_cast<size_t>(list.wall[sk])];
        const Vec2 d = xi - closest_point_on_segment(xi, wl.a, wl.b);
        const double dist2 = dot(d, d);
        if (!wl.active || dist2 >= ri * ri || dist2 == 0.0) {
          list.wall_history[sk] = 0.0;
          continue;
        }
        const double dist = std::sqrt(dist2);
        const Vec2 nrm = d * (1.0 / dist);
        const double overlap = ri - dist;
        const Vec2 li = nrm * -(ri - 0.5 * overlap);
        const Vec2 v_rel = vi + cross(om_i, li);
        const double eta = two_zeta_wall_sqrt_k * std::sqrt(mi);
        const ContactCoefficients c{model.k_n, model.k_t, eta, eta, wl.friction};
        const ContactForce f = contact_force(c, nrm, overlap, v_rel, dt, list.wall_history[sk]);
        f_host += f.force;
        t_host += cross(xi + li - Xi, f.force);
        if constexpr (free_subs) {
          f_sub += f.force;
          t_sub += cross(li, f.force);
          touching += f.normal > 0.0;
        }
      }
      if constexpr (free_subs) {
        b.fx[si] = f_sub.x;
        b.fy[si] = f_sub.y;
        b.torque[si] = t_sub;
        b.touching[si] = touching;
      }
    }
    h.fx[hi] = f_host.x;
    h.fy[hi] = f_host.y;
    h.torque[hi] = t_host;
  }
}

// Adds the reactions where the host's sub-spheres are the j side (their slots are
// contiguous: the transpose is ordered by sub-sphere, and a host's sub-spheres are
// contiguous), the body forces, and for free sub-spheres their own j-side sums and the
// restoring reaction.
template <SubSphereMotion Motion>
void gather(World& w, const NeighborList& list, const PairForces& pf, double drag, bool restoring_reaction) {
  constexpr bool free_subs = Motion == SubSphereMotion::free;
  Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  const long n = static_cast<long>(h.size());
#pragma omp parallel for schedule(static)
  for (long il = 0; il < n; ++il) {
    const size_t i = static_cast<size_t>(il);
    const Vec2 X{h.x[i], h.y[i]};
    // Rotational drag with the same time constant as the translational one: c I / M.
    Vec2 f = Vec2{h.fx[i], h.fy[i]} + w.gravity * h.mass[i] - Vec2{h.vx[i], h.vy[i]} * drag;
    double t = h.torque[i] - drag * h.omega[i] / (h.mass[i] * h.inv_inertia[i]);
    const size_t m0 = static_cast<size_t>(h.sub_begin[i]), m1 = m0 + static_cast<size_t>(h.sub_count[i]);
    for (int32_t c = list.col_begin[m0]; c < list.col_begin[m1]; ++c) {
      const size_t k = static_cast<size_t>(list.col_pair[static_cast<size_t>(c)]);
      f += Vec2{pf.fx[k], pf.fy[k]};
      t += pf.t_host[k];
    }
    if constexpr (free_subs) {
      for (size_t m = m0; m < m1; ++m) {
        Vec2 fm{b.fx[m], b.fy[m]};
        double tm = b.torque[m];
        int32_t touching = b.touching[m];
        for (int32_t c = list.col_begin[m]; c < list.col_begin[m + 1]; ++c) {
          const size_t k = static_cast<size_t>(list.col_pair[static_cast<size_t>(c)]);
          fm += Vec2{pf.fx[k], pf.fy[k]};
          tm += pf.t_sub[k];
          touching += pf.fx[k] != 0.0 || pf.fy[k] != 0.0;
        }
        b.fx[m] = fm.x;
        b.fy[m] = fm.y;
        b.torque[m] = tm;
        b.touching[m] = touching;
        if (restoring_reaction) {  // -R at the anchor x_m - dzeta
          const Vec2 R{b.rx[m], b.ry[m]};
          f -= R;
          t -= cross(Vec2{b.x[m], b.y[m]} - Vec2{b.zx[m], b.zy[m]} - X, R);
        }
      }
    }
    h.fx[i] = f.x;
    h.fy[i] = f.y;
    h.torque[i] = t;
  }
}

}  // namespace

void compute_contact_forces(World& w, NeighborList& list, const ContactModel& model, double dt, double drag,
                            SubSphereMotion motion, bool restoring_reaction, PairForces& out) {
  const size_t pairs = list.pair_count();
  out.fx.resize(pairs);
  out.fy.resize(pairs);
  out.t_host.resize(pairs);
  if (motion == SubSphereMotion::free) {
    out.t_sub.resize(pairs);
    contact_stage<SubSphereMotion::free>(w, list, model, dt, out);
    gather<SubSphereMotion::free>(w, list, out, drag, restoring_reaction);
  } else {
    contact_stage<SubSphereMotion::slaved>(w, list, model, dt, out);
    gather<SubSphereMotion::slaved>(w, list, out, drag, false);
  }
}

ContactStats contact_stats(const World& w, const NeighborList& list) {
  const SubSpheres& b = w.subs;
  ContactStats s;
  for (size_t i = 0; i < b.size(); ++i) {
    const Vec2 xi{b.x[i], b.y[i]};
    for (int32_t k = list.row_begin[i]; k < list.row_begin[i + 1]; ++k) {
      const size_t j = static_cast<size_t>(list.partner[static_cast<size_t>(k)]);
      const double overlap = b.radius[i] + b.radius[j] - norm(xi - Vec2{b.x[j], b.y[j]});
      if (overlap > 0.0) {
        ++s.contacts;
        s.max_overlap = std::max(s.max_overlap, overlap);
      }
    }
    for (int32_t k = list.wall_begin[i]; k < list.wall_begin[i + 1]; ++k) {
      const Wall& wl = w.walls[static_cast<size_t>(list.wall[static_cast<size_t>(k)])];
      if (!wl.active) continue;
      const double overlap = b.radius[i] - norm(xi - closest_point_on_segment(xi, wl.a, wl.b));
      if (overlap > 0.0) {
        ++s.wall_contacts;
        s.max_overlap = std::max(s.max_overlap, overlap);
      }
    }
  }
  return s;
}

}  // namespace sipdem
