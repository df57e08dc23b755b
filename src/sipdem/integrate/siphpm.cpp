#include "sipdem/integrate/siphpm.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "sipdem/physics/restoring_spring.hpp"

namespace sipdem {

namespace {

constexpr int max_touching = 8;  // the drive is linearised for 0..8 touching contacts

// For n touching contacts, K = k_r + n k_c (the linearised drive, restoring_spring.hpp)
// and the exact propagator of m_p y'' + eta_r y' + K y = 0 over dt.
struct Propagators {
  std::array<OscillatorStep, max_touching + 1> step;
  std::array<double, max_touching + 1> inv_stiffness;  // 1 / K: no division per sub-sphere
};

Propagators make_propagators(const SiphpmParams& p, double dt) {
  Propagators t;
  for (int n = 0; n <= max_touching; ++n) {
    const double k = p.k_r + n * p.k_c;
    t.step[static_cast<size_t>(n)] = OscillatorStep::make(k / p.m_p, 0.5 * p.eta_r / p.m_p, dt);
    t.inv_stiffness[static_cast<size_t>(n)] = 1.0 / k;
  }
  return t;
}

// One host as its sub-spheres' anchors see it: pose at t + dt, velocities at the half
// step, accelerations from the forces of the previous step.
struct AnchorFrame {
  Vec2 X, V, A;
  double om, alpha, c, s;
};

struct Deviation {
  Vec2 z, zv;
};

// Eq. 7 in the anchor frame for sub-sphere m, any force on it, either integrator:
// m_p dzeta'' = F_{i,m} + R + m_p (g - a_anchor), with R by eq. 4. `r` is its lever
// R(phi_i) s_m.
Deviation advance_one(const AnchorFrame& f, const SubSpheres& b, size_t m, Vec2 r, Vec2 g, const SiphpmParams& p,
                      const Propagators& t, double dt) {
  const Vec2 a_anchor = f.A + cross(f.alpha, r) - r * (f.om * f.om);
  const Vec2 f_c{b.fx[m], b.fy[m]};
  const Vec2 drive = f_c + (g - a_anchor) * p.m_p;
  Vec2 z{b.zx[m], b.zy[m]}, zv{b.zvx[m], b.zvy[m]};
  if (p.integrator == RestoringIntegrator::exact) {
    const size_t n = static_cast<size_t>(std::min(b.touching[m], max_touching));
    const double k_lin = static_cast<double>(n) * p.k_c;
    const Vec2 z_eq = (drive + z * k_lin) * t.inv_stiffness[n];
    const OscillatorStep& st = t.step[n];
    const Vec2 y0 = z - z_eq;
    return {z_eq + y0 * st.a + zv * st.b, y0 * st.c + zv * st.d};
  }
  zv += (drive + restoring_force(p.k_r, p.eta_r, z, zv)) * (dt / p.m_p);
  return {z + zv * dt, zv};
}

// The exact update of the contact-free sub-spheres [m0, m1) of one host, the same
// equation as advance_one with F = 0 and K = k_r, rearranged. With no contact force the
// equilibrium z_eq = m_p (g - a_anchor) / k_r is affine in the body-frame offset s_m,
// and so, over the step, are the new dzeta and dzeta_dot:
//     z_eq = G + [[P, Q], [-Q, P]] s_m,  G = q (g - A),  P = w c + a s,  Q = a c - w s,
//     q = m_p / k_r,  w = q Omega^2,  a = q alpha  (c, s = cos, sin phi_i);
//     dzeta' = (1 - st.a) z_eq + st.a dzeta + st.b dzeta_dot,
//     dzeta_dot' = -st.c z_eq + st.c dzeta + st.d dzeta_dot.
// Twenty multiply-adds per sub-sphere and no per-sub-sphere force, count or position
// to read or write: most sub-spheres of a bed touch nothing, and this loop over the
// contiguous arrays is what their update costs (it vectorises). Returns the largest
// |dzeta|^2 of the range.
double advance_contact_free(const AnchorFrame& f, SubSpheres& b, size_t m0, size_t m1, Vec2 g, const SiphpmParams& p,
                            const Propagators& t) {
  const OscillatorStep& st = t.step[0];
  const double q = p.m_p * t.inv_stiffness[0];
  const Vec2 G = (g - f.A) * q;
  const double w = q * f.om * f.om, a = q * f.alpha;
  const double P = w * f.c + a * f.s, Q = a * f.c - w * f.s;
  const double e1 = 1.0 - st.a, e2 = -st.c;
  const double g1x = e1 * G.x, g1y = e1 * G.y, p1 = e1 * P, q1 = e1 * Q;
  const double g2x = e2 * G.x, g2y = e2 * G.y, p2 = e2 * P, q2 = e2 * Q;
  const double* __restrict ox = b.ox.data();
  const double* __restrict oy = b.oy.data();
  double* __restrict zx = b.zx.data();
  double* __restrict zy = b.zy.data();
  double* __restrict zvx = b.zvx.data();
  double* __restrict zvy = b.zvy.data();
  double worst_sq = 0.0;
#pragma omp simd reduction(max : worst_sq)
  for (size_t m = m0; m < m1; ++m) {
    const double nzx = g1x + p1 * ox[m] + q1 * oy[m] + st.a * zx[m] + st.b * zvx[m];
    const double nzy = g1y - q1 * ox[m] + p1 * oy[m] + st.a * zy[m] + st.b * zvy[m];
    const double nvx = g2x + p2 * ox[m] + q2 * oy[m] + st.c * zx[m] + st.d * zvx[m];
    const double nvy = g2y - q2 * ox[m] + p2 * oy[m] + st.c * zy[m] + st.d * zvy[m];
    zx[m] = nzx;
    zy[m] = nzy;
    zvx[m] = nvx;
    zvy[m] = nvy;
    worst_sq = std::max(worst_sq, nzx * nzx + nzy * nzy);
  }
  return worst_sq;
}

}  // namespace

double advance_subspheres_siphpm(World& w, const NeighborList& list, const HostRotations& rot, const SiphpmParams& p,
                                 double dt, RestoringReaction& reaction) {
  const Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  const Propagators t = make_propagators(p, dt);
  const Vec2 g = w.gravity;
  // The contact-free path needs the exact integrator; the reaction needs every
  // sub-sphere's velocity, so it takes the general path throughout.
  const bool split = p.integrator == RestoringIntegrator::exact && !p.reaction;
  if (p.reaction) {
    reaction.fx.assign(h.size(), 0.0);
    reaction.fy.assign(h.size(), 0.0);
    reaction.torque.assign(h.size(), 0.0);
  }
  const long nh = static_cast<long>(h.size());
  // The largest |dzeta|^2, rooted once at the end (the root is monotonic, so the same
  // value): a root per sub-sphere in the loop's dependency chain cost a fifth of it.
  double worst_sq = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst_sq)
  for (long il = 0; il < nh; ++il) {
    const size_t i = static_cast<size_t>(il);
    const double inv_m = h.inv_mass[i], inv_i = h.inv_inertia[i];
    const AnchorFrame f{{h.x[i], h.y[i]}, {h.vx[i], h.vy[i]},  {h.fx[i] * inv_m, h.fy[i] * inv_m},
                        h.omega[i],       h.torque[i] * inv_i, rot.cos[i], rot.sin[i]};
    const size_t m0 = static_cast<size_t>(h.sub_begin[i]), m1 = m0 + static_cast<size_t>(h.sub_count[i]);
    auto general = [&](size_t m) {
      const Vec2 r = rotate(Vec2{b.ox[m], b.oy[m]}, f.c, f.s);
      const Deviation d = advance_one(f, b, m, r, g, p, t, dt);
      if (p.reaction) {  // the R of the step that balances m_p dv = (F + R + m_p g) dt
        const Vec2 v = f.V + cross(f.om, r) + d.zv;
        const Vec2 R = (v - Vec2{b.prev_vx[m], b.prev_vy[m]}) * (p.m_p / dt) - Vec2{b.fx[m], b.fy[m]} - g * p.m_p;
        b.prev_vx[m] = v.x;
        b.prev_vy[m] = v.y;
        reaction.fx[i] += R.x;
        reaction.fy[i] += R.y;
        reaction.torque[i] += cross(r, R);
      }
      b.zx[m] = d.z.x;
      b.zy[m] = d.z.y;
      b.zvx[m] = d.zv.x;
      b.zvy[m] = d.zv.y;
      worst_sq = std::max(worst_sq, dot(d.z, d.z));
    };
    if (!split) {
      for (size_t m = m0; m < m1; ++m) general(m);
      continue;
    }
    // The host's forced sub-spheres (ascending) by the general path, the runs between
    // them by the contact-free one.
    size_t from = m0;
    for (int32_t k = list.forced_begin[i]; k < list.forced_begin[i + 1]; ++k) {
      const size_t m = static_cast<size_t>(list.forced_sub[static_cast<size_t>(k)]);
      worst_sq = std::max(worst_sq, advance_contact_free(f, b, from, m, g, p, t));
      general(m);
      from = m + 1;
    }
    worst_sq = std::max(worst_sq, advance_contact_free(f, b, from, m1, g, p, t));
  }
  return std::sqrt(worst_sq);
}

}  // namespace sipdem
