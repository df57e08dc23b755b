#include "sipdem/integrate/siphpm.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "sipdem/geometry/lanes.hpp"

namespace sipdem {

namespace {

constexpr int max_touching = 8;  // the drive is linearised for 0..8 touching contacts

// For n touching contacts, K = k_r + n k_c (the linearised drive, restoring_spring.hpp)
// and the exact propagator of m_p y'' + eta_r y' + K y = 0 over dt, each coefficient in
// both lanes: a sub-sphere looks them up by its n and uses them as they are.
struct Linearised {
  Lanes a, b, c, d;  // the propagator (OscillatorStep)
  Lanes inv_k;       // 1 / K: no division per sub-sphere
  Lanes k_lin;       // n k_c
};
struct Propagators {
  std::array<Linearised, max_touching + 1> by_touching;
};

Propagators make_propagators(const SiphpmParams& p, double dt) {
  Propagators t;
  for (int n = 0; n <= max_touching; ++n) {
    const double k = p.k_r + n * p.k_c;
    const OscillatorStep st = OscillatorStep::make(k / p.m_p, 0.5 * p.eta_r / p.m_p, dt);
    t.by_touching[static_cast<size_t>(n)] = {splat(st.a), splat(st.b), splat(st.c), splat(st.d), splat(1.0 / k),
                                             splat(n * p.k_c)};
  }
  return t;
}

// One host as its sub-spheres' anchors see it: pose at t + dt, velocities at the half
// step, accelerations from the forces of the previous step.
struct AnchorFrame {
  Lanes X, V, A;
  double om, alpha, c, s;
};

// Eq. 7 in the anchor frame for sub-sphere m, any force on it, either integrator:
// m_p dzeta'' = F_{i,m} + R + m_p (g - a_anchor), with R by eq. 4. `r` is its lever
// R(phi_i) s_m. In Lanes: x and y at once, the same bits as the Vec2 form (this and the
// position are the update's whole cost per stepped sub-sphere).
struct LaneDeviation {
  Lanes z, zv;
};
[[gnu::always_inline]] inline LaneDeviation advance_one(const AnchorFrame& f, Lanes f_c, int32_t touching, Lanes z,
                                                        Lanes zv, Lanes r, Vec2 g, const SiphpmParams& p,
                                                        const Propagators& t, double dt) {
  const Lanes a_anchor = f.A + swapped(r) * perp_factor(f.alpha) - r * (f.om * f.om);
  const Lanes drive = f_c + (lanes(g) - a_anchor) * p.m_p;
  if (p.integrator == RestoringIntegrator::exact) {
    const Linearised& st = t.by_touching[static_cast<size_t>(std::min(touching, max_touching))];
    const Lanes z_eq = (drive + z * st.k_lin) * st.inv_k;
    const Lanes y0 = z - z_eq;
    return {z_eq + y0 * st.a + zv * st.b, y0 * st.c + zv * st.d};
  }
  zv += (drive + restoring_force(p.k_r, p.eta_r, z, zv)) * (dt / p.m_p);
  return {z + zv * dt, zv};
}

// The free response advanced by one step: advance_one with F = 0 (so K = k_r) applied to
// the affine map. Its equilibrium z_eq = m_p (g - a_anchor(s)) / k_r is itself affine in s:
//     z_eq(s) = G + s.x (P, -Q) + s.y (Q, P),  G = q (g - A),  P = w c + a s,  Q = a c - w s,
//     q = m_p / k_r,  w = q Omega^2,  a = q alpha  (c, s = cos, sin phi_i),
// and each part of the map takes the oscillator step of advance_one,
//     dzeta' = (1 - st.a) z_eq + st.a dzeta + st.b dzeta_dot,
//     dzeta_dot' = -st.c z_eq + st.c dzeta + st.d dzeta_dot.
// The s.y part of z_eq is the s.x part turned by 90 degrees, and the step's coefficients
// are scalars, so the s.y columns of the map stay the s.x columns turned (from zero, and
// rounding is symmetric in sign, so to the bit): they are set, not advanced.
// In Lanes, as advance_one (the same bits as the Vec2 form).
void advance_free_response(FreeResponse& h, const AnchorFrame& f, Vec2 g, const SiphpmParams& p, const Propagators& t) {
  const Linearised& st = t.by_touching[0];  // no contact: K = k_r
  const double q = p.m_p * st.inv_k[0];
  const double w = q * f.om * f.om, a = q * f.alpha;
  const double P = w * f.c + a * f.s, Q = a * f.c - w * f.s;
  const auto advance = [&](Vec2& z, Vec2& v, Lanes z_eq) {
    const Lanes z_old = lanes(z), v_old = lanes(v);
    store(z, z_eq * (1.0 - st.a) + z_old * st.a + v_old * st.b);
    store(v, z_eq * -st.c + z_old * st.c + v_old * st.d);
  };
  advance(h.z0, h.v0, (lanes(g) - f.A) * q);
  advance(h.z_sx, h.v_sx, lanes(P, -Q));
  store(h.z_sy, swapped(lanes(h.z_sx)) * perp_factor(1.0));  // perp: exact, as the negation
  store(h.v_sy, swapped(lanes(h.v_sx)) * perp_factor(1.0));
}

// The arrays the update reads and writes, as raw pointers held in registers: reached
// through the vectors, every store of a Vec2 (a memcpy, lanes.hpp, which may alias
// anything) would reload each data pointer.
struct UpdateArrays {
  const double *ox, *oy;
  Vec2* force;
  int32_t* touching;
  Vec2 *dzeta, *dzeta_rate, *prev_v;
  double *x, *y;

  explicit UpdateArrays(SubSpheres& b)
      : ox(b.ox.data()), oy(b.oy.data()), force(b.force.data()), touching(b.touching.data()), dzeta(b.dzeta.data()),
        dzeta_rate(b.dzeta_rate.data()), prev_v(b.prev_v.data()), x(b.x.data()), y(b.y.data()) {}
};

// Steps sub-sphere m of host i by eq. 7 (and with the reaction on, adds its R to the
// host's sums), and stores where it now is, anchor + dzeta, for the contact stage (which
// forms the velocity u_m + dzeta_dot itself, for the touching pairs alone). Its force
// sums, read here as the step's drive, are cleared for the contact stage to fill: their
// cache lines are here already, where the contact stage would need a pass over the
// forced set. Returns its new |dzeta|^2.
[[gnu::always_inline]] inline double step_subsphere(const UpdateArrays& b, size_t m, size_t i, const AnchorFrame& f,
                                                    Vec2 g, const SiphpmParams& p, const Propagators& t, double dt,
                                                    RestoringReaction& reaction) {
  const Lanes r = rotated(lanes(b.ox[m], b.oy[m]), f.c, f.s);
  const Lanes f_c = lanes(b.force[m]);
  const LaneDeviation d = advance_one(f, f_c, b.touching[m], lanes(b.dzeta[m]), lanes(b.dzeta_rate[m]), r, g, p, t, dt);
  b.force[m] = {};
  b.touching[m] = 0;
  if (p.reaction) {  // the R of the step that balances m_p dv = (F + R + m_p g) dt
    const Lanes v = f.V + swapped(r) * perp_factor(f.om) + d.zv;
    const Vec2 R = vec2((v - lanes(b.prev_v[m])) * (p.m_p / dt) - f_c - lanes(g) * p.m_p);
    store(b.prev_v[m], v);
    reaction.fx[i] += R.x;
    reaction.fy[i] += R.y;
    reaction.torque[i] += cross(vec2(r), R);
  }
  store(b.dzeta[m], d.z);
  store(b.dzeta_rate[m], d.zv);
  const Lanes x = f.X + r + d.z;
  b.x[m] = x[0];
  b.y[m] = x[1];
  return dot(d.z, d.z);
}

// An offset y taken `phi` ago, carried to now by the unforced oscillator.
[[gnu::always_inline]] inline Deviation carried(Vec2 y, Vec2 yv, const OscillatorStep& phi) {
  return {y * phi.a + yv * phi.b, y * phi.c + yv * phi.d};
}

[[gnu::always_inline]] inline Deviation response_at(const FreeResponse& h, Vec2 s) {
  return {h.z0 + h.z_sx * s.x + h.z_sy * s.y, h.v0 + h.v_sx * s.x + h.v_sy * s.y};
}

// The deviation of a sub-sphere at offset s whose offset from the free response, now, is y.
[[gnu::always_inline]] inline Deviation restored(const FreeResponse& h, Vec2 s, const Deviation& y) {
  const Deviation r = response_at(h, s);
  return {r.z + y.z, r.zv + y.zv};
}

// A bound on the largest |dzeta| the update leaves, from maxima of squares rooted once
// at the end (a root per host or sub-sphere would sit in the loop's chain): the largest
// |dzeta|^2 of a stepped sub-sphere, and over the hosts, the largest |z0|^2, reach^2
// |z_sx|^2 and residual_bound. A sub-sphere that follows its host's free response is
// within |z0| + reach (|z_sx| + |z_sy|) + residual_bound of its anchor (s within reach;
// |z_sy| = |z_sx|), so within the sum of the largest of each term over the hosts.
double deviation_bound(double stepped_sq, double z0_sq, double slope_sq, double residual) {
  return std::max(std::sqrt(stepped_sq), std::sqrt(z0_sq) + 2.0 * std::sqrt(slope_sq) + residual);
}

}  // namespace

bool uses_free_response(const SiphpmParams& p) {
  return p.integrator == RestoringIntegrator::exact && !p.reaction && !p.step_all;
}

double advance_subspheres_siphpm(World& w, const NeighborList& list, const HostRotations& rot, const SiphpmParams& p,
                                 double dt, RestoringReaction& reaction) {
  Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  const Propagators t = make_propagators(p, dt);
  const Vec2 g = w.gravity;
  const bool free_response = uses_free_response(p);
  if (p.reaction) {
    reaction.fx.assign(h.size(), 0.0);
    reaction.fy.assign(h.size(), 0.0);
    reaction.torque.assign(h.size(), 0.0);
  }
  const long nh = static_cast<long>(h.size());
  double worst_sq = 0.0, z0_sq = 0.0, slope_sq = 0.0, residual = 0.0;  // deviation_bound's parts
#pragma omp parallel reduction(max : worst_sq, z0_sq, slope_sq, residual)
  {
    const UpdateArrays a(b);
    // The forced sub-spheres crowd into the bed's host range: interleaved chunks of 16
    // keep the loads even, and they are the contact stage's own split, so each thread
    // then reads the positions it has just written. (Each host's work is its own and the
    // reductions are maxima, so the split changes no bit.)
#pragma omp for schedule(static, 16)
    for (long il = 0; il < nh; ++il) {
      const size_t i = static_cast<size_t>(il);
      const double inv_m = h.inv_mass[i], inv_i = h.inv_inertia[i];
      const AnchorFrame f{.X = lanes(h.x[i], h.y[i]),
                          .V = lanes(h.vx[i], h.vy[i]),
                          .A = lanes(h.fx[i], h.fy[i]) * inv_m,
                          .om = h.omega[i],
                          .alpha = h.torque[i] * inv_i,
                          .c = rot.cos[i],
                          .s = rot.sin[i]};
      if (!free_response) {
        for (int32_t m = h.sub_begin[i]; m < h.sub_begin[i] + h.sub_count[i]; ++m)
          worst_sq = std::max(worst_sq, step_subsphere(a, static_cast<size_t>(m), i, f, g, p, t, dt, reaction));
        continue;
      }
      advance_free_response(h.free_response[i], f, g, p, t);
      const FreeResponse& fr = h.free_response[i];
      z0_sq = std::max(z0_sq, dot(fr.z0, fr.z0));
      slope_sq = std::max(slope_sq, h.reach[i] * h.reach[i] * dot(fr.z_sx, fr.z_sx));
      residual = std::max(residual, fr.residual_bound);
      for (int32_t k = list.forced_begin[i], k1 = list.forced_begin[i + 1]; k < k1; ++k) {
        const size_t m = static_cast<size_t>(list.forced_sub[static_cast<size_t>(k)]);
        worst_sq = std::max(worst_sq, step_subsphere(a, m, i, f, g, p, t, dt, reaction));
      }
    }
  }
  return deviation_bound(worst_sq, z0_sq, slope_sq, residual);
}

void assign_stepped_subspheres(World& w, const NeighborList& list, const SiphpmParams& p) {
  Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  const bool free_response = uses_free_response(p);
  const double w2 = p.k_r / p.m_p;
  const long nh = static_cast<long>(h.size());
#pragma omp parallel
  {
    OffsetPropagator offsets(p, w.time);
#pragma omp for schedule(static, 16)
    for (long il = 0; il < nh; ++il) {
      const size_t i = static_cast<size_t>(il);
      FreeResponse& fr = h.free_response[i];
      // Every offset of the host is carried to now (one propagator for all, since they
      // were taken together at the last build), so they stay referred to one time.
      const bool current = fr.since == w.time;  // place_subspheres_siphpm carried them
      const OscillatorStep& phi = offsets.since(fr.since);
      double bound_sq = 0.0;
      int32_t k = list.forced_begin[i];
      for (int32_t mi = h.sub_begin[i]; mi < h.sub_begin[i] + h.sub_count[i]; ++mi) {
        const size_t m = static_cast<size_t>(mi);
        const bool forced = k < list.forced_begin[i + 1] && list.forced_sub[static_cast<size_t>(k)] == mi;
        k += forced ? 1 : 0;
        // No contact force can reach it before the next build. Only a sub-sphere that was
        // stepped can hold sums (with the free response, the stepped ones were the forced set).
        if (!forced && (b.stepped[m] || !free_response)) {
          b.force[m] = {};
          b.touching[m] = 0;
        }
        if (!free_response) {  // every sub-sphere is stepped
          b.stepped[m] = 1;
          continue;
        }
        const bool stepped = b.stepped[m] != 0;
        if (forced && stepped) continue;
        const Vec2 z = b.dzeta[m], zv = b.dzeta_rate[m];
        Deviation d;
        if (stepped) {  // leaves the forced set: its offset from the free response now
          const Deviation r = response_at(fr, {b.ox[m], b.oy[m]});
          d = {z - r.z, zv - r.zv};
        } else {  // its offset carried to now, and if it enters the set, its deviation
          d = current ? Deviation{z, zv} : carried(z, zv, phi);
          if (forced) d = restored(fr, {b.ox[m], b.oy[m]}, d);
        }
        // The unforced oscillator does not gain energy w^2 |y|^2 + |y'|^2, so an offset's
        // |y| stays within its square root over w from now on.
        if (!forced) bound_sq = std::max(bound_sq, dot(d.z, d.z) + dot(d.zv, d.zv) / w2);
        b.dzeta[m] = d.z;
        b.dzeta_rate[m] = d.zv;
        b.stepped[m] = forced ? 1 : 0;
      }
      if (!free_response) continue;
      fr.since = w.time;
      fr.residual_bound = std::sqrt(bound_sq);
    }
  }
}

OffsetPropagator::OffsetPropagator(const SiphpmParams& p, double now)
    : w2_(p.k_r / p.m_p), beta_(0.5 * p.eta_r / p.m_p), now_(now) {}

const OscillatorStep& OffsetPropagator::since(double t) {
  if (t != since_) {
    since_ = t;
    phi_ = OscillatorStep::make(w2_, beta_, now_ - t);
  }
  return phi_;
}

DeviationReader::DeviationReader(const World& w, const SiphpmParams& p) : w_(w), offsets_(p, w.time) {}

Deviation DeviationReader::operator()(size_t m) {
  const SubSpheres& b = w_.subs;
  const Vec2 z = b.dzeta[m], zv = b.dzeta_rate[m];
  if (b.stepped[m]) return {z, zv};
  const FreeResponse& fr = w_.hosts.free_response[static_cast<size_t>(b.host[m])];
  return restored(fr, {b.ox[m], b.oy[m]}, carried(z, zv, offsets_.since(fr.since)));
}

void place_subspheres_siphpm(World& w, const SiphpmParams& p, bool carry_offsets) {
  Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  const long nh = static_cast<long>(h.size());
#pragma omp parallel
  {
    DeviationReader read(w, p);
    OffsetPropagator offsets(p, w.time);
#pragma omp for schedule(static)
    for (long il = 0; il < nh; ++il) {
      const size_t i = static_cast<size_t>(il);
      place_subspheres_rigidly(w, i, i + 1);
      FreeResponse& fr = h.free_response[i];
      const bool carry = carry_offsets && fr.since != w.time;
      const OscillatorStep* phi = carry ? &offsets.since(fr.since) : nullptr;
      for (int32_t mi = h.sub_begin[i]; mi < h.sub_begin[i] + h.sub_count[i]; ++mi) {
        const size_t m = static_cast<size_t>(mi);
        Deviation d;
        if (carry && !b.stepped[m]) {  // as DeviationReader, keeping the carried offset
          const Deviation y = carried(b.dzeta[m], b.dzeta_rate[m], *phi);
          b.dzeta[m] = y.z;
          b.dzeta_rate[m] = y.zv;
          d = restored(fr, {b.ox[m], b.oy[m]}, y);
        } else {
          d = read(m);
        }
        b.x[m] += d.z.x;
        b.y[m] += d.z.y;
        b.vx[m] += d.zv.x;
        b.vy[m] += d.zv.y;
      }
      if (carry) fr.since = w.time;
    }
  }
}

SkinDeviation skin_deviation(const World& w, const SiphpmParams& p) {
  SkinDeviation d;
  const SubSpheres& b = w.subs;
  if (!b.free_state) return d;  // rigid: no deviations
  DeviationReader read(w, p);
  for (size_t m = 0; m < b.size(); ++m) {
    const double z = norm(read(m).z);
    d.max = std::max(d.max, z);
    d.mean += z;
  }
  if (b.size() > 0) d.mean /= static_cast<double>(b.size());
  return d;
}

}  // namespace sipdem
