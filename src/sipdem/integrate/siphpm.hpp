#pragma once
// The SIPHPM sub-sphere stage (paper eq. 4, 7): every sub-sphere is its own particle of
// mass m_p, held to its anchor on the host border by the damped restoring spring.
// Hosts still move by eq. 5-6 with the contact forces on their sub-spheres (the contact
// and gather stages are shared with `rigid`).
//
// Eq. 8 (the sub-sphere spin) is not integrated: by design the tangential slip at a
// contact is taken from the host spin plus the sub-sphere's deviation rate, never from
// a free sub-sphere spin (free spins would act as ball bearings and friction would
// vanish), so the spin would feed nothing.
#include "sipdem/neighbor/neighbor_list.hpp"
#include "sipdem/physics/restoring_spring.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

enum class RestoringIntegrator {
  exact,     // exact damped-oscillator solution over the step (stable at any dt)
  explicit_, // symplectic Euler of eq. 7 (reference; needs dt well below 2 / w_r)
};

struct SiphpmParams {
  double m_p = 0.0;      // sub-sphere mass, kg
  double k_r = 0.0;      // restoring stiffness, N/m
  double eta_r = 0.0;    // restoring damping, N s/m
  double k_c = 0.0;      // contact stiffness, for the linearisation of the drive, N/m
  bool reaction = false; // restoring_reaction: the host receives -R (conserves momentum)
  RestoringIntegrator integrator = RestoringIntegrator::exact;
};

// Advances the deviation of every sub-sphere over dt (its position and velocity are
// then anchor + dzeta and u_m + dzeta_dot; place_subspheres writes them out). Call
// after the hosts drifted (poses at t + dt, `rot` their rotations, velocities at the
// half step); uses the
// contact forces of the sub-spheres and the forces of the hosts from the end of the
// previous step as the frozen drive. `list` is the current neighbour list: outside its
// forced set a sub-sphere has no contact force, and its update takes a shorter path
// with the same result. With the reaction on, fills `reaction` (and the sub-spheres'
// prev_vx, prev_vy). Returns the largest |dzeta|.
double advance_subspheres_siphpm(World& w, const NeighborList& list, const HostRotations& rot, const SiphpmParams& p,
                                 double dt, RestoringReaction& reaction);

}  // namespace sipdem
