#pragma once
// The plain form of one siphpm sub-sphere step (paper eq. 4, 7), the reference that the
// optimised update of integrate/siphpm.cpp (free responses, ForcedStepMap, PackedVec2) is
// tested against (tests/test_siphpm_reference.cpp). Written for reading, term by term in
// Vec2 as the equations state them, for one sub-sphere at a time.
#include <cstdint>

#include "sipdem/geometry/vec2.hpp"
#include "sipdem/integrate/siphpm.hpp"

namespace sipdem {

// The host's motion as a sub-sphere's anchor sees it over one step: its angle at the
// step's end, its spin at the half step, and its accelerations from the forces of the
// previous step (what the update freezes as the drive).
struct AnchorMotion {
  double angle = 0.0;  // phi_i, rad
  double omega = 0.0;  // Omega_i, rad/s
  Vec2 accel;          // A_i = F_i / M_i, m/s^2
  double alpha = 0.0;  // alpha_i = T_i / I_i, rad/s^2
};

// Advances the deviation d = (dzeta, dzeta_dot) of one sub-sphere at body-frame offset s,
// of mass m_p on the restoring spring k_r, eta_r of its host's shape (`spring`), over dt
// by eq. 7 in the anchor frame,
//     m_p dzeta'' = F_{i,m} + R + m_p (g - a_anchor),   R = -k_r dzeta - eta_r dzeta_dot  (eq. 4),
//     a_anchor = A_i + alpha_i x r - Omega_i^2 r,       r = R(phi_i) s,
// with F_{i,m} = `contact_force` frozen over the step. The exact integrator linearises the
// contact force about the step's start with `touching` contacts (K = k_r + n k_c, n capped
// at max_linearised_touching) and takes the damped oscillator's exact solution about
// the equilibrium (restoring_spring.hpp); the explicit one takes a symplectic Euler step.
Deviation reference_subsphere_step(const AnchorMotion& host, Vec2 s, const Deviation& d, Vec2 contact_force,
                                   int32_t touching, Vec2 g, const RestoringSpring& spring, const SiphpmParams& p,
                                   double dt);

}  // namespace sipdem
