#pragma once
// The damped restoring spring of the SIPHPM model (paper eq. 4) and the exact update of
// a sub-sphere about its anchor over one time step.
//
// Each sub-sphere S_{i,m} has its own position x_m and velocity v_m (mass m_p). Its
// anchor on the host border is a_m = X_i + R(phi_i) s_m, moving with u_m = V_i +
// Omega_i x (a_m - X_i). With the deviation dzeta = x_m - a_m, eq. 4 reads
//     R = -k_r dzeta - eta_r dzeta_dot                                         (eq. 4)
// (the paper writes the offset towards the anchor; the force pulls the sub-sphere back).
// In the frame of the anchor, eq. 7 becomes
//     m_p dzeta'' = F_{i,m} + R + m_p g - m_p a_anchor,
// a damped oscillator driven by the contact force and the anchor's acceleration.
//
// Stable update at the contact-limited dt. A light sub-sphere on a stiff spring has
// w_r = sqrt(k_r / m_p) far above the contact frequency of the hosts, so explicit
// integration would force a tiny dt. Over one step we hold the drive constant and
// linearise the contact force about the start of the step, F(x) ~ F_0 - K_c (dzeta -
// dzeta_0), with K_c = k_c times the sub-sphere's touching contacts; the remaining
// linear oscillator
//     m_p y'' + eta_r y' + (k_r + K_c) y = 0,   y = dzeta - dzeta_eq,
//     dzeta_eq = (F_0 + K_c dzeta_0 + m_p g - m_p a_anchor) / (k_r + K_c),
// is advanced by its exact solution, which is unconditionally stable. The only error is
// that of the frozen drive: O(dt) in the drive's rate of change, vanishing in the
// quasi-static limit the model is meant for (a pseudo-rigid skin, dzeta << d_s).
#include <cmath>
#include <vector>

#include "sipdem/geometry/vec2.hpp"

namespace sipdem {

// With restoring_reaction, the restoring forces of one step summed per host: the sum
// of R over its sub-spheres and their moment about its centroid (levers to the
// anchors). The host receives minus these (contact_forces.hpp). Transient: written by
// the sub-sphere update, read by the gather of the same step.
struct RestoringReaction {
  std::vector<double> fx, fy;  // N
  std::vector<double> torque;  // N m
};

// Eq. 4, for a Vec2 or PackedVec2 (packed_vec2.hpp) deviation.
template <class V>
V restoring_force(double k_r, double eta_r, V dzeta, V dzeta_dot) {
  return dzeta * -k_r - dzeta_dot * eta_r;
}

// The exact propagator of y'' + 2 beta y' + w^2 y = 0 over dt:
//   [y(dt), y'(dt)] = [[a, b], [c, d]] [y(0), y'(0)].
struct OscillatorStep {
  double a, b, c, d;

  static OscillatorStep make(double w2, double beta, double dt) {
    const double disc = beta * beta - w2;
    const double decay = std::exp(-beta * dt);
    if (std::abs(disc) <= 1e-12 * w2) {  // critical damping
      return {decay * (1.0 + beta * dt), decay * dt, -decay * beta * beta * dt, decay * (1.0 - beta * dt)};
    }
    if (disc < 0.0) {  // underdamped
      const double wd = std::sqrt(-disc);
      const double cs = std::cos(wd * dt), sn = std::sin(wd * dt);
      return {decay * (cs + beta / wd * sn), decay * sn / wd, -decay * w2 / wd * sn, decay * (cs - beta / wd * sn)};
    }
    // overdamped: roots r1, r2 = -beta +- s
    const double s = std::sqrt(disc);
    const double e1 = std::exp((-beta + s) * dt), e2 = std::exp((-beta - s) * dt);
    const double r1 = -beta + s, r2 = -beta - s;
    return {(r1 * e2 - r2 * e1) / (r1 - r2), (e1 - e2) / (r1 - r2), r1 * r2 * (e2 - e1) / (r1 - r2),
            (r1 * e1 - r2 * e2) / (r1 - r2)};
  }
};

}  // namespace sipdem
