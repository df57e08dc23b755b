#include "sipdem/physics/contact_forces.hpp"

#include <algorithm>
#include <cmath>

#include "sipdem/physics/contact_law.hpp"

namespace sipdem {

namespace {

// How the sub-spheres move, which decides what the stage reads and writes: slaved
// sub-spheres (rigid) sit at their anchors X + R(phi) s_m with the velocity V + Omega x
// r, and need no force sums of their own; free sub-spheres (siphpm) sit at anchor +
// dzeta with velocity u_m + dzeta_dot, and receive their own F_{i,m} and touching counts
// (subs.force, touching).
enum class SubSphereMotion { slaved, free };

// Where sub-sphere m of host i stands: X_i + rotate(o_m, c_i, s_i), the same arithmetic
// for both models. Slaved ones (rigid) are placed from their host's pose (X_i, phi_i) at
// their body-frame offsets s_m, as place_subspheres_rigidly places them, so a rigid
// step writes no per-sub-sphere state; free ones (siphpm) from their host's free frame
// at their placement offsets (free_motion.hpp), as place_subspheres_siphpm places them.
template <SubSphereMotion Motion>
[[gnu::always_inline]] inline Vec2 subsphere_position(const World& w, const HostRotations& rot, const FreeFrames* f,
                                                      size_t m, size_t i) {
  if constexpr (Motion == SubSphereMotion::free) {
    return frame_position((*f)[i], w.subs.placed[m]);
  } else {
    const Vec2 r = rotate(Vec2{w.subs.ox[m], w.subs.oy[m]}, rot.cos[i], rot.sin[i]);
    return {w.hosts.x[i] + r.x, w.hosts.y[i] + r.y};
  }
}

// Its velocity, for position x: V_i + Omega_i x (x - X_i) if slaved; eq. 7's v_m = u_m +
// dzeta_dot if free, V' + rotate(placed, vc, vs) + placed_rate from the free frame
// (free_motion.hpp). No velocity is stored: only touching pairs need one, so it is
// formed here, for them alone.
template <SubSphereMotion Motion>
[[gnu::always_inline]] inline Vec2 subsphere_velocity(const World& w, const FreeFrames* f, size_t m, size_t i, Vec2 x) {
  const Hosts& h = w.hosts;
  if constexpr (Motion == SubSphereMotion::free) {
    return frame_velocity((*f)[i], w.subs.placed[m], w.subs.placed_rate[m]);
  } else {
    return Vec2{h.vx[i], h.vy[i]} + cross(h.omega[i], x - Vec2{h.x[i], h.y[i]});
  }
}

// A free sub-sphere given its first force joins its host's stepped ones (free_motion.hpp).
// Called only by the thread that owns host i, and no other reads the flag in the stage.
[[gnu::always_inline]] inline void mark_stepped(SubSpheres& b, SteppedSubSpheres& st, const Hosts& h, size_t m,
                                                size_t i) {
  if (b.stepped[m]) return;
  b.stepped[m] = 1;
  st.sub[static_cast<size_t>(h.sub_begin[i] + st.count[i]++)] = static_cast<int32_t>(m);
}

template <SubSphereMotion Motion>
ContactStats contact_stage(World& w, NeighborList& list, const HostRotations& rot, const ContactModel& model, double dt,
                           FreeMotion* free, PairForces& out) {
  constexpr bool free_subs = Motion == SubSphereMotion::free;
  SubSpheres& b = w.subs;
  Hosts& h = w.hosts;
  const FreeFrames* frames = free_subs ? &free->frames : nullptr;
  const double two_zeta_sqrt_k = 2.0 * model.zeta * std::sqrt(model.k_n);
  const double two_zeta_wall_sqrt_k = 2.0 * model.zeta_wall * std::sqrt(model.k_n);
  const long n_hosts = static_cast<long>(h.size());


  // Hosts are listed in pour order, so the bed's contacts crowd into one index range:
  // small interleaved chunks keep the threads' loads even. Each host's sums are its own,
  // so the split does not change a bit of the result.
  int64_t contacts = 0, wall_contacts = 0;
  double max_overlap = 0.0;
#pragma omp parallel for schedule(static, 16) reduction(+ : contacts, wall_contacts) reduction(max : max_overlap)
  for (long il = 0; il < n_hosts; ++il) {
    const size_t hi = static_cast<size_t>(il);
    const Vec2 Xi{h.x[hi], h.y[hi]};
    const double om_i = h.omega[hi];
    const double mi = h.mass[hi];
    Vec2 f_host;
    double t_host = 0.0;
    // Only the host's sub-spheres with a listed pair or wall: most of a clump's are
    // inside the bed's skin of other clumps' reach, never near anything.
    for (int32_t a = list.near_begin[hi]; a < list.near_begin[hi + 1]; ++a) {
      const size_t si = static_cast<size_t>(list.near_sub[static_cast<size_t>(a)]);
      const int32_t k0 = list.row_begin[si], k1 = list.row_begin[si + 1];
      const int32_t w0 = list.wall_begin[si], w1 = list.wall_begin[si + 1];
      const Vec2 xi = subsphere_position<Motion>(w, rot, frames, si, hi);
      // its velocity, for touching pairs only (most listed ones do not touch)
      const auto vi = [&] { return subsphere_velocity<Motion>(w, frames, si, hi, xi); };
      const double ri = b.radius[si];
      // Its own sums (free only), from the pairs and walls where it overlaps: `reached`
      // decides whether they are written, one flag rather than a test of the count and
      // both force components per near sub-sphere.
      Vec2 f_sub;
      int32_t touching = 0;
      bool reached = false;
      const auto add_to_own = [&](const ContactForce& f) {
        if constexpr (free_subs) {
          f_sub += f.force;
          touching += f.normal > 0.0;
          reached = true;
        }
      };
      for (int32_t k = k0; k < k1; ++k) {
        const size_t sk = static_cast<size_t>(k);
        const size_t j = static_cast<size_t>(list.partner[sk]);
        const size_t hj = static_cast<size_t>(b.host[j]);
        const Vec2 xj = subsphere_position<Motion>(w, rot, frames, j, hj);
        const Vec2 d = xi - xj;
        const double rj = b.radius[j];
        const double rsum = ri + rj;
        const double dist2 = dot(d, d);
        if (dist2 >= rsum * rsum || dist2 == 0.0) {
          // Only a flag is written for the many listed pairs that do not touch: the
          // gather skips them, and a spring that is already zero stays unwritten.
          out.active[sk] = 0;
          if (list.history[sk] != 0.0) list.history[sk] = 0.0;
          continue;
        }
        const double dist = std::sqrt(dist2);
        const Vec2 nrm = d * (1.0 / dist);
        const double overlap = rsum - dist;
        ++contacts;
        max_overlap = std::max(max_overlap, overlap);
        const Vec2 Xj{h.x[hj], h.y[hj]};
        // Contact point at the middle of the overlap; levers from each sub-sphere centre.
        const Vec2 li = nrm * -(ri - 0.5 * overlap);
        const Vec2 lj = nrm * (rj - 0.5 * overlap);
        const Vec2 vj = subsphere_velocity<Motion>(w, frames, j, hj, xj);
        const Vec2 v_rel = (vi() + cross(om_i, li)) - (vj + cross(h.omega[hj], lj));
        const double mj = h.mass[hj];
        const double eta = two_zeta_sqrt_k * std::sqrt(mi * mj / (mi + mj));
        const ContactCoefficients c{model.k_n, model.k_t, eta, eta, model.mu};
        const ContactForce f = contact_force(c, nrm, overlap, v_rel, dt, list.history[sk]);
        const Vec2 point = xi + li;
        f_host += f.force;
        t_host += cross(point - Xi, f.force);
        out.active[sk] = f.force.x != 0.0 || f.force.y != 0.0;
        out.fx[sk] = -f.force.x;
        out.fy[sk] = -f.force.y;
        out.t_host[sk] = cross(point - Xj, -f.force);
        add_to_own(f);
      }
      for (int32_t k = w0; k < w1; ++k) {
        const size_t sk = static_cast<size_t>(k);
        const Wall& wl = w.walls[static_cast<size_t>(list.wall[sk])];
        const Vec2 d = xi - closest_point_on_segment(xi, wl.a, wl.b);
        const double dist2 = dot(d, d);
        if (!wl.active || dist2 >= ri * ri || dist2 == 0.0) {
          if (list.wall_history[sk] != 0.0) list.wall_history[sk] = 0.0;
          continue;
        }
        const double dist = std::sqrt(dist2);
        const Vec2 nrm = d * (1.0 / dist);
        const double overlap = ri - dist;
        ++wall_contacts;
        max_overlap = std::max(max_overlap, overlap);
        const Vec2 li = nrm * -(ri - 0.5 * overlap);
        const Vec2 v_rel = vi() + cross(om_i, li);
        const double eta = two_zeta_wall_sqrt_k * std::sqrt(mi);
        const ContactCoefficients c{model.k_n, model.k_t, eta, eta, wl.friction};
        const ContactForce f = contact_force(c, nrm, overlap, v_rel, dt, list.wall_history[sk]);
        f_host += f.force;
        t_host += cross(xi + li - Xi, f.force);
        add_to_own(f);
      }
      // The i-side sums; the gather adds the j side. Most near sub-spheres touch nothing
      // and keep the zero they entered with, their cache lines unwritten.
      if constexpr (free_subs) {
        if (reached) {  // with a zero force it is stepped once and dropped, y still zero
          b.force[si] = f_sub;
          b.touching[si] = touching;
          mark_stepped(b, free->stepped, h, si, hi);
        }
      }
    }
    h.fx[hi] = f_host.x;
    h.fy[hi] = f_host.y;
    h.torque[hi] = t_host;
  }
  return {contacts, wall_contacts, max_overlap};
}

// Adds the reactions where the host's sub-spheres are the j side (their slots are
// contiguous: the transpose is ordered by sub-sphere, and a host's sub-spheres are
// contiguous), the body forces, and the restoring reaction; free sub-spheres receive
// their j-side shares too, in the same fixed order, and join the stepped ones.
template <SubSphereMotion Motion>
void gather(World& w, const NeighborList& list, const PairForces& pf, double drag, FreeMotion* free,
            const RestoringReaction* reaction) {
  constexpr bool free_subs = Motion == SubSphereMotion::free;
  Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  const long n = static_cast<long>(h.size());
#pragma omp parallel for schedule(static, 16)
  for (long il = 0; il < n; ++il) {
    const size_t i = static_cast<size_t>(il);
    // Rotational drag with the same time constant as the translational one: c I / M.
    Vec2 f = Vec2{h.fx[i], h.fy[i]} + w.gravity * h.mass[i] - Vec2{h.vx[i], h.vy[i]} * drag;
    double t = h.torque[i] - drag * h.omega[i] / (h.mass[i] * h.inv_inertia[i]);
    const size_t m0 = static_cast<size_t>(h.sub_begin[i]), m1 = m0 + static_cast<size_t>(h.sub_count[i]);
    for (int32_t c = list.col_begin[m0]; c < list.col_begin[m1]; ++c) {
      const size_t k = static_cast<size_t>(list.col_pair[static_cast<size_t>(c)]);
      if (!pf.active[k]) continue;
      f += Vec2{pf.fx[k], pf.fy[k]};
      t += pf.t_host[k];
      if constexpr (free_subs) {  // onto the i-side sum of the contact stage (or zero)
        const size_t m = static_cast<size_t>(list.partner[k]);
        b.force[m] += Vec2{pf.fx[k], pf.fy[k]};
        ++b.touching[m];
        mark_stepped(b, free->stepped, h, m, i);
      }
    }
    if (reaction) {  // -R of the step at the anchors (siphpm)
      f -= Vec2{reaction->fx[i], reaction->fy[i]};
      t -= reaction->torque[i];
    }
    h.fx[i] = f.x;
    h.fy[i] = f.y;
    h.torque[i] = t;
  }
}

}  // namespace

ContactStats compute_contact_forces(World& w, NeighborList& list, const HostRotations& rot, const ContactModel& model,
                                    double dt, double drag, FreeMotion* free, const RestoringReaction* reaction,
                                    PairForces& out) {
  const size_t pairs = list.pair_count();
  out.fx.resize(pairs);
  out.fy.resize(pairs);
  out.t_host.resize(pairs);
  out.active.resize(pairs);
  if (free) {
    const ContactStats stats = contact_stage<SubSphereMotion::free>(w, list, rot, model, dt, free, out);
    gather<SubSphereMotion::free>(w, list, out, drag, free, reaction);
    return stats;
  }
  const ContactStats stats = contact_stage<SubSphereMotion::slaved>(w, list, rot, model, dt, nullptr, out);
  gather<SubSphereMotion::slaved>(w, list, out, drag, nullptr, nullptr);
  return stats;
}

}  // namespace sipdem
