#include "sipdem/physics/contact_forces.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "sipdem/integrate/host_integration.hpp"
#include "sipdem/neighbor/work_split.hpp"
#include "sipdem/physics/contact_law.hpp"

namespace sipdem {

namespace {

// How the sub-spheres move, which decides what the stage reads and writes: slaved
// sub-spheres (rigid) sit at their anchors X + R(phi) s_m with the velocity V + Omega x
// r, and need no force sums of their own; free sub-spheres (siphpm) sit at anchor +
// dzeta with velocity u_m + dzeta_dot, and receive their own F_{i,m} and touching counts
// (subs.free_sub_state[m].force, touching).
enum class SubSphereMotion { slaved, free };

// The arrays the contact stage reads and writes, as raw pointers taken once per thread
// and held in registers: reached through the vectors, every store of a flag (a uint8_t,
// which may alias anything) would reload each data pointer. `frames` and the free
// arrays are null for slaved sub-spheres.
struct StageArrays {
  const double *hx, *hy, *hvx, *hvy, *omega, *mass, *cos, *sin;
  const double *ox, *oy, *radius;
  const int32_t* host;
  const FreeFrame* frames;
  const Vec2* placement_offset;
  FreeSubSphereState* free_sub_state;
  int16_t *touching, *perturbed;
  double *host_fx, *host_fy, *host_torque;
  const int32_t *listed_sub_begin, *listed_sub, *row_begin, *partner, *wall_begin, *wall;
  double *history, *wall_history;
  uint8_t* active;
  double *pair_fx, *pair_fy, *pair_t_host;

  StageArrays(World& w, const HostRotations& rot, FreeMotion* free, NeighborList& list, PairForces& out)
      : hx(w.hosts.x.data()), hy(w.hosts.y.data()), hvx(w.hosts.vx.data()), hvy(w.hosts.vy.data()),
        omega(w.hosts.omega.data()), mass(w.hosts.mass.data()), cos(rot.cos.data()), sin(rot.sin.data()),
        ox(w.subs.ox.data()), oy(w.subs.oy.data()), radius(w.subs.radius.data()), host(w.subs.host.data()),
        frames(free ? free->frames.data() : nullptr), placement_offset(w.subs.placement_offset.data()),
        free_sub_state(w.subs.free_sub_state.data()), touching(w.subs.touching.data()),
        perturbed(w.subs.perturbed.data()), host_fx(w.hosts.fx.data()), host_fy(w.hosts.fy.data()),
        host_torque(w.hosts.torque.data()), listed_sub_begin(list.listed_sub_begin.data()),
        listed_sub(list.listed_sub.data()), row_begin(list.row_begin.data()), partner(list.partner.data()),
        wall_begin(list.wall_begin.data()), wall(list.wall.data()), history(list.history.data()),
        wall_history(list.wall_history.data()),
        active(out.active.data()), pair_fx(out.fx.data()), pair_fy(out.fy.data()), pair_t_host(out.t_host.data()) {}
};

// How host i places its sub-spheres, the same arithmetic for both models: slaved ones
// (rigid) from its pose (X_i, phi_i) at their body-frame offsets s_m, as
// place_subspheres_rigidly places them, so a rigid step writes no per-sub-sphere state;
// free ones (siphpm) from its free frame at their placement offsets (free_motion.hpp), as
// place_subspheres_siphpm places them. HostPlacement<Motion> is what the stage holds per
// host for that: SlavedHost, the host's index, its pose read where it is used (held in
// registers, it crowds the pair loop); FreeHost, a copy of its free frame, taken once
// per host since the stage's stores (the sub-spheres' sums, of doubles) may alias it.
struct SlavedHost {
  size_t index;
};
struct FreeHost {
  FreeFrame frame;
};
template <SubSphereMotion Motion>
using HostPlacement = std::conditional_t<Motion == SubSphereMotion::free, FreeHost, SlavedHost>;
template <SubSphereMotion Motion>
[[gnu::always_inline]] inline HostPlacement<Motion> host_placement(const StageArrays& a, size_t i) {
  if constexpr (Motion == SubSphereMotion::free) {
    return {a.frames[i]};
  } else {
    return {i};
  }
}

// Where sub-sphere m of host h stands: X_i + rotate(o_m, c_i, s_i).
template <SubSphereMotion Motion>
[[gnu::always_inline]] inline Vec2 subsphere_position(const StageArrays& a, size_t m, const HostPlacement<Motion>& h) {
  if constexpr (Motion == SubSphereMotion::free) {
    return frame_position(h.frame, a.placement_offset[m]);
  } else {
    const Vec2 r = rotate(Vec2{a.ox[m], a.oy[m]}, a.cos[h.index], a.sin[h.index]);
    return {a.hx[h.index] + r.x, a.hy[h.index] + r.y};
  }
}

// Its velocity, for position x: V_i + Omega_i x (x - X_i) if slaved; eq. 7's v_m = u_m +
// dzeta_dot if free, V' + rotate(placement offset, vc, vs) + placement_velocity from the free frame
// (free_motion.hpp). No velocity is stored: only touching pairs need one, so it is
// formed here, for them alone.
template <SubSphereMotion Motion>
[[gnu::always_inline]] inline Vec2 subsphere_velocity(const StageArrays& a, size_t m, const HostPlacement<Motion>& h,
                                                      Vec2 x) {
  if constexpr (Motion == SubSphereMotion::free) {
    return frame_velocity(h.frame, a.placement_offset[m], a.free_sub_state[m].placement_velocity);
  } else {
    const size_t i = h.index;
    return Vec2{a.hvx[i], a.hvy[i]} + cross(a.omega[i], x - Vec2{a.hx[i], a.hy[i]});
  }
}

// A free sub-sphere given its first force joins its host's perturbed ones (free_motion.hpp).
// Called only by the thread that owns host i, and no other reads the flag in the stage.
[[gnu::always_inline]] inline void mark_perturbed(int16_t* perturbed, PerturbedSubSpheres& st, const Hosts& h, size_t m,
                                                size_t i) {
  if (perturbed[m]) return;
  perturbed[m] = 1;
  st.sub[static_cast<size_t>(h.sub_begin[i] + st.count[i]++)] = static_cast<int32_t>(m);
}

// Where a sub-sphere of radius ri overlaps another or a wall: d from the other's centre
// (or the wall's nearest point) to it, dist2 = |d|^2 > 0, contact within `reach` (r_i +
// r_j, or r_i + the wall's radius). The contact point is at the middle of the overlap; `lever` runs to it
// from the sub-sphere's centre.
struct Overlap {
  Vec2 nrm;       // unit normal, from the other towards this sub-sphere
  double overlap; // m
  Vec2 lever;     // m
};
[[gnu::always_inline]] inline Overlap overlap_of(Vec2 d, double dist2, double reach, double ri) {
  const double dist = std::sqrt(dist2);
  const Vec2 nrm = d * (1.0 / dist);
  const double overlap = reach - dist;
  return {nrm, overlap, nrm * -(ri - 0.5 * overlap)};
}

// Host i's listed sub-sphere pairs with one other host or wall: d from the other's centre
// (or the wall's nearest point) to x_i, dist2 = |d|^2; they touch where 0 < dist2 < reach^2.
struct Gap {
  Vec2 d;
  double dist2;
  bool touches(double reach) const { return dist2 < reach * reach && dist2 != 0.0; }
};
[[gnu::always_inline]] inline Gap wall_gap(Vec2 xi, const Wall& wl) {
  const Vec2 d = xi - closest_point_on_segment(xi, wl.a, wl.b);
  return {d, wl.active ? dot(d, d) : 0.0};
}

// per_host_pair damping: the touching sub-sphere pairs n between host i and each other
// host, and each wall, at this step, whose dashpots get eta / sqrt(n). Every pair of i
// with a host j > i is in i's rows (a host's sub-spheres are numbered together), so the
// thread that owns i counts them all. A host touches a handful of others: a short list.
struct HostPairCounts {
  std::vector<std::pair<int32_t, int32_t>> partners;  // (host j, or -1 - wall index; n)

  void add(int32_t key) {
    for (auto& [k, n] : partners)
      if (k == key) {
        ++n;
        return;
      }
    partners.emplace_back(key, 1);
  }
  double damping_scale(int32_t key) const {
    for (const auto& [k, n] : partners)
      if (k == key) return 1.0 / std::sqrt(static_cast<double>(n));
    return 1.0;
  }
};

// Counts host hi's touching pairs, by the same tests as the contact stage's.
template <SubSphereMotion Motion>
void count_host_pairs(const World& w, const StageArrays& a, size_t hi, const HostPlacement<Motion>& host_i,
                      HostPairCounts& counts) {
  counts.partners.clear();
  for (int32_t n = a.listed_sub_begin[hi]; n < a.listed_sub_begin[hi + 1]; ++n) {
    const size_t si = static_cast<size_t>(a.listed_sub[static_cast<size_t>(n)]);
    const Vec2 xi = subsphere_position<Motion>(a, si, host_i);
    const double ri = a.radius[si];
    for (int32_t k = a.row_begin[si]; k < a.row_begin[si + 1]; ++k) {
      const size_t j = static_cast<size_t>(a.partner[static_cast<size_t>(k)]);
      const size_t hj = static_cast<size_t>(a.host[j]);
      const Vec2 d = xi - subsphere_position<Motion>(a, j, host_placement<Motion>(a, hj));
      if (Gap{d, dot(d, d)}.touches(ri + a.radius[j])) counts.add(static_cast<int32_t>(hj));
    }
    for (int32_t k = a.wall_begin[si]; k < a.wall_begin[si + 1]; ++k) {
      const int32_t wi = a.wall[static_cast<size_t>(k)];
      const Wall& wl = w.walls[static_cast<size_t>(wi)];
      if (wall_gap(xi, wl).touches(ri + wl.radius)) counts.add(-1 - wi);
    }
  }
}

template <SubSphereMotion Motion, Damping DampingRule>
ContactStats contact_stage(World& w, NeighborList& list, const HostRotations& rot, const ContactModel& model, double dt,
                           FreeMotion* free, PairForces& out) {
  constexpr bool free_subs = Motion == SubSphereMotion::free;
  constexpr bool per_host_pair = DampingRule == Damping::per_host_pair;
  const double two_zeta_sqrt_k = 2.0 * model.zeta * std::sqrt(model.k_n);
  const double two_zeta_wall_sqrt_k = 2.0 * model.zeta_wall * std::sqrt(model.k_n);
  const long n_hosts = static_cast<long>(w.hosts.size());

  // Each thread takes one contiguous range of hosts, its share of the work (work_split.hpp,
  // adapted from this stage's times): hosts near in index are near in space, so what one
  // thread writes the other seldom reads. Each host's sums are its own, so the split does
  // not change a bit of the result.
  int64_t contacts = 0, wall_contacts = 0;
  double max_overlap = 0.0;
  PassTimes times;
#pragma omp parallel reduction(+ : contacts, wall_contacts) reduction(max : max_overlap)
  {
    const double started = times.start();
    const StageArrays a(w, rot, free, list, out);
    HostPairCounts counts;
    const HostRange range = thread_work_range(list.host_work, n_hosts);
    for (long il = range.begin; il < range.end; ++il) {
      const size_t hi = static_cast<size_t>(il);
      const HostPlacement<Motion> host_i = host_placement<Motion>(a, hi);
      if constexpr (per_host_pair) count_host_pairs<Motion>(w, a, hi, host_i, counts);
      const Vec2 Xi{a.hx[hi], a.hy[hi]};
      const double om_i = a.omega[hi];
      const double mi = a.mass[hi];
      Vec2 f_host;
      double t_host = 0.0;
      // Only the host's sub-spheres with a listed pair or wall: most of a clump's are
      // inside the bed's skin of other clumps' reach, never near anything.
      for (int32_t n = a.listed_sub_begin[hi]; n < a.listed_sub_begin[hi + 1]; ++n) {
        const size_t si = static_cast<size_t>(a.listed_sub[static_cast<size_t>(n)]);
        const int32_t k0 = a.row_begin[si], k1 = a.row_begin[si + 1];
        const int32_t w0 = a.wall_begin[si], w1 = a.wall_begin[si + 1];
        const Vec2 xi = subsphere_position<Motion>(a, si, host_i);
        // its velocity, for touching pairs only (most listed ones do not touch)
        const auto vi = [&] { return subsphere_velocity<Motion>(a, si, host_i, xi); };
        const double ri = a.radius[si];
        // Its own sums (free only): the i side, from the pairs and walls where it
        // overlaps, added where it overlaps (the gather adds the j side). They enter at
        // zero, as the update leaves them, so most listed sub-spheres, which touch nothing,
        // keep the zero and their lines unwritten; one that overlaps is perturbed, with a
        // zero force once and then dropped, its offset still zero. The record is the one
        // vi() read its placement_velocity from. Its touching count and its flag are
        // written once, after its pairs and walls: the pair loop then holds two counts,
        // not three more arrays.
        int32_t overlaps = 0, touches = 0;
        const auto add_to_subsphere_force = [&](const ContactForce& f) {
          if constexpr (free_subs) {
            a.free_sub_state[si].force += f.force;
            ++overlaps;
            touches += f.normal > 0.0;
          }
        };
        for (int32_t k = k0; k < k1; ++k) {
          const size_t sk = static_cast<size_t>(k);
          const size_t j = static_cast<size_t>(a.partner[sk]);
          const size_t hj = static_cast<size_t>(a.host[j]);
          // j's placement is taken where each use needs it, not held: held, all of a free
          // frame would be loaded for every listed pair, where most need only its position.
          const Vec2 xj = subsphere_position<Motion>(a, j, host_placement<Motion>(a, hj));
          const Vec2 d = xi - xj;
          const double rj = a.radius[j];
          const double rsum = ri + rj;
          const double dist2 = dot(d, d);
          if (!Gap{d, dist2}.touches(rsum)) {
            // Only a flag is written for the many listed pairs that do not touch: the
            // gather skips them, and a spring that is already zero stays unwritten.
            a.active[sk] = 0;
            if (a.history[sk] != 0.0) a.history[sk] = 0.0;
            continue;
          }
          const auto [nrm, overlap, li] = overlap_of(d, dist2, rsum, ri);
          ++contacts;
          max_overlap = std::max(max_overlap, overlap);
          const Vec2 Xj{a.hx[hj], a.hy[hj]};
          const Vec2 lj = nrm * (rj - 0.5 * overlap);  // the lever from j's centre
          const Vec2 vj = subsphere_velocity<Motion>(a, j, host_placement<Motion>(a, hj), xj);
          const Vec2 v_rel = (vi() + cross(om_i, li)) - (vj + cross(a.omega[hj], lj));
          const double mj = a.mass[hj];
          double eta = two_zeta_sqrt_k * std::sqrt(mi * mj / (mi + mj));
          if constexpr (per_host_pair) eta *= counts.damping_scale(static_cast<int32_t>(hj));
          const ContactCoefficients c{model.k_n, model.k_t, eta, eta, pair_friction(model, w, hi, hj)};
          const ContactForce f = contact_force(c, nrm, overlap, v_rel, dt, a.history[sk]);
          const Vec2 point = xi + li;
          f_host += f.force;
          t_host += cross(point - Xi, f.force);
          a.active[sk] = f.force.x != 0.0 || f.force.y != 0.0;
          a.pair_fx[sk] = -f.force.x;
          a.pair_fy[sk] = -f.force.y;
          a.pair_t_host[sk] = cross(point - Xj, -f.force);
          add_to_subsphere_force(f);
        }
        for (int32_t k = w0; k < w1; ++k) {
          const size_t sk = static_cast<size_t>(k);
          const int32_t wi = a.wall[sk];
          const Wall& wl = w.walls[static_cast<size_t>(wi)];
          const Gap g = wall_gap(xi, wl);
          if (!g.touches(ri + wl.radius)) {
            if (a.wall_history[sk] != 0.0) a.wall_history[sk] = 0.0;
            continue;
          }
          const auto [nrm, overlap, li] = overlap_of(g.d, g.dist2, ri + wl.radius, ri);
          ++wall_contacts;
          max_overlap = std::max(max_overlap, overlap);
          const Vec2 v_rel = vi() + cross(om_i, li);
          double eta = two_zeta_wall_sqrt_k * std::sqrt(mi);
          if constexpr (per_host_pair) eta *= counts.damping_scale(-1 - wi);
          const ContactCoefficients c{model.k_n, model.k_t, eta, eta, wl.friction};
          const ContactForce f = contact_force(c, nrm, overlap, v_rel, dt, a.wall_history[sk]);
          f_host += f.force;
          t_host += cross(xi + li - Xi, f.force);
          add_to_subsphere_force(f);
        }
        if constexpr (free_subs) {
          if (overlaps > 0) {
            a.touching[si] = static_cast<int16_t>(a.touching[si] + touches);
            mark_perturbed(a.perturbed, free->perturbed, w.hosts, si, hi);
          }
        }
      }
      a.host_fx[hi] = f_host.x;
      a.host_fy[hi] = f_host.y;
      a.host_torque[hi] = t_host;
    }
    times.stop(started);
  }
  list.host_work.adapt(HostPass::contact, times, n_hosts);
  return {contacts, wall_contacts, max_overlap};
}

// The gather's arrays as raw pointers, as StageArrays for the contact stage.
struct GatherArrays {
  const double *vx, *vy, *omega, *mass, *inv_inertia;
  double *fx, *fy, *torque;
  const int32_t *sub_begin, *sub_count, *col_begin, *col_pair, *partner;
  const uint8_t* active;
  const double *pair_fx, *pair_fy, *pair_t_host;
  FreeSubSphereState* free_sub_state;
  int16_t *touching, *perturbed;

  GatherArrays(World& w, const NeighborList& list, const PairForces& pf)
      : vx(w.hosts.vx.data()), vy(w.hosts.vy.data()), omega(w.hosts.omega.data()), mass(w.hosts.mass.data()),
        inv_inertia(w.hosts.inv_inertia.data()), fx(w.hosts.fx.data()), fy(w.hosts.fy.data()),
        torque(w.hosts.torque.data()), sub_begin(w.hosts.sub_begin.data()), sub_count(w.hosts.sub_count.data()),
        col_begin(list.col_begin.data()), col_pair(list.col_pair.data()), partner(list.partner.data()),
        active(pf.active.data()), pair_fx(pf.fx.data()), pair_fy(pf.fy.data()), pair_t_host(pf.t_host.data()),
        free_sub_state(w.subs.free_sub_state.data()), touching(w.subs.touching.data()),
        perturbed(w.subs.perturbed.data()) {}
};

// Adds the reactions where the host's sub-spheres are the j side (their slots are
// contiguous: the transpose is ordered by sub-sphere, and a host's sub-spheres are
// contiguous), the body forces, and the restoring reaction; free sub-spheres receive
// their j-side shares too, in the same fixed order, and join the perturbed ones.
template <SubSphereMotion Motion>
void gather(World& w, NeighborList& list, const PairForces& pf, double drag, double closing_half_dt,
            FreeMotion* free, const RestoringReaction* reaction) {
  constexpr bool free_subs = Motion == SubSphereMotion::free;
  const Vec2 gravity = w.gravity;
  const long n = static_cast<long>(w.hosts.size());
  PassTimes times;
#pragma omp parallel
  {
    const double started = times.start();
    const GatherArrays a(w, list, pf);
    const HostRange range = thread_work_range(list.host_work, n, HostPass::gather);
    for (long il = range.begin; il < range.end; ++il) {
      const size_t i = static_cast<size_t>(il);
      // Rotational drag with the same time constant as the translational one: c I / M.
      // Read only with a drag: a fixed host (inv_inertia = 0) would make it 0/0.
      Vec2 f = Vec2{a.fx[i], a.fy[i]} + gravity * a.mass[i] - Vec2{a.vx[i], a.vy[i]} * drag;
      double t = a.torque[i];
      if (drag != 0.0) t -= drag * a.omega[i] / (a.mass[i] * a.inv_inertia[i]);
      const size_t m0 = static_cast<size_t>(a.sub_begin[i]), m1 = m0 + static_cast<size_t>(a.sub_count[i]);
      for (int32_t c = a.col_begin[m0]; c < a.col_begin[m1]; ++c) {
        const size_t k = static_cast<size_t>(a.col_pair[static_cast<size_t>(c)]);
        if (!a.active[k]) continue;
        f += Vec2{a.pair_fx[k], a.pair_fy[k]};
        t += a.pair_t_host[k];
        if constexpr (free_subs) {  // onto the i-side sum of the contact stage (or zero)
          const size_t m = static_cast<size_t>(a.partner[k]);
          a.free_sub_state[m].force += Vec2{a.pair_fx[k], a.pair_fy[k]};
          ++a.touching[m];
          mark_perturbed(a.perturbed, free->perturbed, w.hosts, m, i);
        }
      }
      if (reaction) {  // -R of the step at the anchors (siphpm)
        f -= Vec2{reaction->fx[i], reaction->fy[i]};
        t -= reaction->torque[i];
      }
      a.fx[i] = f.x;
      a.fy[i] = f.y;
      a.torque[i] = t;
      if (closing_half_dt > 0.0) kick_host(w.hosts, i, closing_half_dt);
    }
    times.stop(started);
  }
  list.host_work.adapt(HostPass::gather, times, n);
}

}  // namespace

void gather_slaved_reactions(World& w, NeighborList& list, const PairForces& pf, double drag,
                             double closing_half_dt) {
  gather<SubSphereMotion::slaved>(w, list, pf, drag, closing_half_dt, nullptr, nullptr);
}

ContactStats compute_contact_forces(World& w, NeighborList& list, const HostRotations& rot, const ContactModel& model,
                                    double dt, double drag, double closing_half_dt, FreeMotion* free,
                                    const RestoringReaction* reaction, PairForces& out) {
  const size_t pairs = list.pair_count();
  out.fx.resize(pairs);
  out.fy.resize(pairs);
  out.t_host.resize(pairs);
  out.active.resize(pairs);
  const bool per_host_pair = model.damping == Damping::per_host_pair;
  if (free) {
    const ContactStats stats =
        per_host_pair ? contact_stage<SubSphereMotion::free, Damping::per_host_pair>(w, list, rot, model, dt, free, out)
                      : contact_stage<SubSphereMotion::free, Damping::per_subsphere_pair>(w, list, rot, model, dt, free,
                                                                                          out);
    gather<SubSphereMotion::free>(w, list, out, drag, closing_half_dt, free, reaction);
    return stats;
  }
  const ContactStats stats =
      per_host_pair ? contact_stage<SubSphereMotion::slaved, Damping::per_host_pair>(w, list, rot, model, dt, nullptr, out)
                    : contact_stage<SubSphereMotion::slaved, Damping::per_subsphere_pair>(w, list, rot, model, dt,
                                                                                          nullptr, out);
  gather_slaved_reactions(w, list, out, drag, closing_half_dt);
  return stats;
}

}  // namespace sipdem
