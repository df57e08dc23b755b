#pragma once
// Stiffness, damping, restitution and contact time of the linear spring-dashpot with no
// tensile force (paper eq. 1), for a pair of effective mass m_eff.
//
// With the tension cut off, a contact ends when the force F = k delta + eta delta_dot
// reaches zero, not when the overlap does (Schwager & Poeschel, Phys. Rev. E 2007). With
// beta = eta / (2 m_eff), w0 = sqrt(k / m_eff), w = sqrt(w0^2 - beta^2), the overlap is
// delta(t) = (v0/w) exp(-beta t) sin(w t) and the force vanishes at
//   w t_c = pi - atan(2 beta w / (w0^2 - 2 beta^2))     (atan2 form, valid for any beta < w0)
// so that  e = exp(-beta t_c) |cos(w t_c) - (beta/w) sin(w t_c)|.
// For beta >= w0 (overdamped, needed for e < exp(-2) = 0.135) the continuation is
// t_c = 2 acosh(zeta) / (w0 sqrt(zeta^2 - 1)); on both branches e = exp(-beta t_c).
// The textbook pair e = exp(-pi zeta / sqrt(1 - zeta^2)), t_c = pi / w holds only when the
// dashpot may pull; with e = 0.5 it would miss the realised restitution by several per cent.
// We invert the exact no-tension e(zeta) by bisection, so the configured e is what a
// head-on collision gives.

namespace sipdem {

// Damping ratio zeta = eta / (2 sqrt(k m_eff)) that gives restitution e (0 < e <= 1).
double damping_ratio_for_restitution(double e);

// e and contact duration of the no-tension law for damping ratio zeta and w0 = sqrt(k/m_eff).
double restitution_for_damping_ratio(double zeta);
double contact_time(double k, double m_eff, double zeta);

// eta_c = 2 zeta sqrt(k m_eff).
double dashpot_for(double k, double m_eff, double zeta);

}  // namespace sipdem
