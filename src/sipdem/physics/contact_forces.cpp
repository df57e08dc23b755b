#include "sipdem/physics/contact_forces.hpp"

#include <algorithm>
#include <cmath>

#include "sipdem/physics/contact_law.hpp"

namespace sipdem {

void compute_contact_forces(World& w, NeighborList& list, const ContactModel& model, double dt,
                            PairForces& out) {
  const SubSpheres& b = w.subs;
  const Hosts& h = w.hosts;
  const long n = static_cast<long>(b.size());
  const size_t pairs = list.pair_count();
  out.fx.resize(pairs);
  out.fy.resize(pairs);
  out.tj.resize(pairs);
  SubSpheres& sum = w.subs;  // only the force fields are written
  const double two_zeta_sqrt_k = 2.0 * model.zeta * std::sqrt(model.k_n);
  const double two_zeta_wall_sqrt_k = 2.0 * model.zeta_wall * std::sqrt(model.k_n);

#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const size_t si = static_cast<size_t>(i);
    const Vec2 xi{b.x[si], b.y[si]};
    const Vec2 vi{b.vx[si], b.vy[si]};
    const double ri = b.radius[si];
    const size_t hi = static_cast<size_t>(b.host[si]);
    const double om_i = h.omega[hi];
    const double mi = h.mass[hi];
    Vec2 f_sum;
    double t_sum = 0.0;
    int32_t touching = 0;
    for (int32_t k = list.row_begin[si]; k < list.row_begin[si + 1]; ++k) {
      const size_t sk = static_cast<size_t>(k);
      const size_t j = static_cast<size_t>(list.partner[sk]);
      const Vec2 d = xi - Vec2{b.x[j], b.y[j]};
      const double rsum = ri + b.radius[j];
      const double dist2 = dot(d, d);
      if (dist2 >= rsum * rsum || dist2 == 0.0) {
        list.history[sk] = 0.0;
        out.fx[sk] = out.fy[sk] = out.tj[sk] = 0.0;
        continue;
      }
      const double dist = std::sqrt(dist2);
      const Vec2 nrm = d * (1.0 / dist);
      const double overlap = rsum - dist;
      const size_t hj = static_cast<size_t>(b.host[j]);
      // Contact point at the middle of the overlap; levers from each sub-sphere centre.
      const Vec2 li = nrm * -(ri - 0.5 * overlap);
      const Vec2 lj = nrm * (b.radius[j] - 0.5 * overlap);
      const Vec2 v_rel = (vi + cross(om_i, li)) - (Vec2{b.vx[j], b.vy[j]} + cross(h.omega[hj], lj));
      const double mj = h.mass[hj];
      const double eta = two_zeta_sqrt_k * std::sqrt(mi * mj / (mi + mj));
      const ContactCoefficients c{model.k_n, model.k_t, eta, eta, model.mu};
      const ContactForce f = contact_force(c, nrm, overlap, v_rel, dt, list.history[sk]);
      f_sum += f.force;
      t_sum += cross(li, f.force);
      touching += f.normal > 0.0;
      out.fx[sk] = -f.force.x;
      out.fy[sk] = -f.force.y;
      out.tj[sk] = cross(lj, -f.force);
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
      f_sum += f.force;
      t_sum += cross(li, f.force);
      touching += f.normal > 0.0;
    }
    sum.touching[si] = touching;
    sum.fx[si] = f_sum.x;
    sum.fy[si] = f_sum.y;
    sum.torque[si] = t_sum;
  }
}

void gather_forces(World& w, const NeighborList& list, const PairForces& pf, double drag, bool restoring_reaction) {
  Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  const long n = static_cast<long>(h.size());
#pragma omp parallel for schedule(static)
  for (long il = 0; il < n; ++il) {
    const size_t i = static_cast<size_t>(il);
    const Vec2 X{h.x[i], h.y[i]};
    Vec2 f = w.gravity * h.mass[i] - Vec2{h.vx[i], h.vy[i]} * drag;
    // Rotational drag with the same time constant as the translational one: c I / M.
    double t = -drag * h.omega[i] / (h.mass[i] * h.inv_inertia[i]);
    const size_t end = static_cast<size_t>(h.sub_begin[i] + h.sub_count[i]);
    for (size_t m = static_cast<size_t>(h.sub_begin[i]); m < end; ++m) {
      Vec2 fm{b.fx[m], b.fy[m]};
      double tm = b.torque[m];
      int32_t touching = b.touching[m];
      for (int32_t c = list.col_begin[m]; c < list.col_begin[m + 1]; ++c) {
        const size_t k = static_cast<size_t>(list.col_pair[static_cast<size_t>(c)]);
        fm += Vec2{pf.fx[k], pf.fy[k]};
        tm += pf.tj[k];
        touching += pf.fx[k] != 0.0 || pf.fy[k] != 0.0;
      }
      b.fx[m] = fm.x;
      b.fy[m] = fm.y;
      b.torque[m] = tm;
      b.touching[m] = touching;
      const Vec2 xm{b.x[m], b.y[m]};
      f += fm;
      t += cross(xm - X, fm) + tm;
      if (restoring_reaction) {  // -R at the anchor x_m - dzeta
        const Vec2 R{b.rx[m], b.ry[m]};
        f -= R;
        t -= cross(xm - Vec2{b.zx[m], b.zy[m]} - X, R);
      }
    }
    h.fx[i] = f.x;
    h.fy[i] = f.y;
    h.torque[i] = t;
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
