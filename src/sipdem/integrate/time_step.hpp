#pragma once
// Choice of the time step for the explicit integration of eq. 5-6 (and later 7-8).
//
// Three limits, the smallest wins:
//  1. contact resolution: dt <= t_c / 25, with t_c the duration of one sub-sphere pair
//     contact between two hosts (m_eff = M/2, no-tension law, restitution.hpp); the
//     guideline in the DEM literature is t_c/20 to t_c/50.
//  2. the stiffest mode: a polygon pressed face to face engages every sub-sphere of the
//     side at once (per_side springs in parallel, m_eff = M/2), and a vertex contact at
//     lever R loads the host through 1/m_eff = 2 (1/M + R^2/I). With
//     w_max^2 = k_c max(2 per_side / M, 2 (1/M + R^2/I)) we take dt <= 0.3 / w_max.
//  3. the damped modes: the dashpot reads the half-step velocity, so velocity Verlet is
//     stable for dt < (2 / w) (sqrt(1 + z^2) - z) (velocity Verlet on a damped oscillator), which
//     shrinks with the mode's damping ratio z. The face mode has z = sqrt(per_side) zeta
//     under per-sub-sphere-pair damping (zeta under per_host_pair); the vertex mode, whose
//     dashpot is sized for m_eff = M/2, has z = zeta sqrt(1 + M R^2 / I). We take dt <= half
//     the smaller bound. Wall contacts have the same z at a lower w and never bind.
// A fixed dt is accepted up to the smaller damped bound (stability_limit). For a
// spheropolygon the same bounds hold with per_side = 2 (a face's two contacts, damped
// per host pair) and the reach as lever arm.
// For siphpm the sub-sphere on its restoring spring adds the mode
// w_p = sqrt((k_r + per_side k_c) / m_p) (a sub-sphere pressed by up to a face's
// worth of contacts) with period 2 pi / w_p. Integrated explicitly it is a further limit,
// dt <= 0.3 / w_p, and its bound 2 / w_p; the exact restoring integrator removes it
// (siphpm.hpp), and the limit is then reported but does not bind.
#include <string>

namespace sipdem {

struct TimeStepInputs {
  double host_mass;      // M, kg
  double host_inertia;   // I, kg m^2
  double reach;          // bounding radius of the host, m
  int per_side;          // sub-spheres along the longest straight run of the border (1 for a circle)
  double k_c;            // N/m
  double zeta;           // damping ratio of particle-particle contacts
  bool per_host_pair_damping = false;  // contact.damping = "per_host_pair"
  bool spheropolygon = false;  // per_side counts a spheropolygon face's contacts (2), not sub-spheres
  // siphpm (m_p = 0: rigid)
  double m_p = 0.0;      // kg
  double k_r = 0.0;      // N/m
  bool restoring_binds = false;  // explicit restoring integration
};

struct TimeStepLimits {
  double contact_time;      // t_c of one pair, s
  double contact_limit;     // t_c / 25, s
  double w_max;             // stiffest mode, rad/s
  double stiffest_limit;    // 0.3 / w_max, s
  double damped_limit;      // half the smaller damped bound, s
  double stability_limit;   // the smaller damped bound (and 2 / w_p when the restoring mode binds), s
  std::string stability_mode;  // which mode sets stability_limit, in words
  double restoring_period = 0.0;  // 2 pi sqrt(m_p / k_r), s (siphpm)
  double restoring_limit = 0.0;   // 0.3 / w_p, s (siphpm)
  double dt;                // the chosen step, s
  std::string reason;       // which limit won, in words
};

// Velocity-Verlet stability bound of a mode of angular frequency w and damping ratio z
// whose dashpot reads half-step velocities: (2 / w) (sqrt(1 + z^2) - z), s.
double damped_stability_bound(double w, double z);

TimeStepLimits time_step_limits(const TimeStepInputs& in);

}  // namespace sipdem
