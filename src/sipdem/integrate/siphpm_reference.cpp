#include "sipdem/integrate/siphpm_reference.hpp"

#include <algorithm>

#include "sipdem/physics/restoring_spring.hpp"

namespace sipdem {

Deviation reference_subsphere_step(const AnchorMotion& host, Vec2 s, const Deviation& d, Vec2 contact_force,
                                   int32_t touching, Vec2 g, const RestoringSpring& spring, const SiphpmParams& p,
                                   double dt) {
  const Vec2 r = rotate(s, host.angle);  // the lever from the centroid to the anchor
  const Vec2 a_anchor = host.accel + cross(host.alpha, r) - r * (host.omega * host.omega);
  const Vec2 drive = contact_force + (g - a_anchor) * spring.m_p;  // F_{i,m} + m_p (g - a_anchor)
  if (p.integrator == RestoringIntegrator::explicit_) {
    const Vec2 rate = d.zv + (drive + restoring_force(spring.k_r, spring.eta_r, d.z, d.zv)) * (dt / spring.m_p);
    return {d.z + rate * dt, rate};
  }
  // m_p y'' + eta_r y' + K y = 0 about dzeta_eq, the linearised contact force pulling
  // back with n k_c (dzeta - dzeta_0)
  const double n_kc = std::min(touching, max_linearised_touching) * p.k_c;
  const double k = spring.k_r + n_kc;
  const Vec2 z_eq = (drive + d.z * n_kc) * (1.0 / k);
  const OscillatorStep phi = OscillatorStep::make(k / spring.m_p, 0.5 * spring.eta_r / spring.m_p, dt);
  const Vec2 y = d.z - z_eq;
  return {z_eq + y * phi.a + d.zv * phi.b, y * phi.c + d.zv * phi.d};
}

}  // namespace sipdem
