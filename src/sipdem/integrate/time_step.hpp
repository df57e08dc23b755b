#pragma once
// Choice of the time step for the explicit integration of eq. 5-6 (and later 7-8).
//
// Two limits, the smaller wins:
//  1. contact resolution: dt <= t_c / 25, with t_c the duration of one sub-sphere pair
//     contact between two hosts (m_eff = M/2, no-tension law, restitution.hpp); the
//     guideline in the DEM literature is t_c/20 to t_c/50.
//  2. the stiffest mode: a polygon pressed face to face engages every sub-sphere of the
//     side at once (per_side springs in parallel, m_eff = M/2), and a vertex contact at
//     lever R loads the host through 1/m_eff = 2 (1/M + R^2/I). With
//     w_max^2 = k_c max(2 per_side / M, 2 (1/M + R^2/I)) we take dt <= 0.3 / w_max,
//     well inside the velocity-Verlet stability bound 2 / w_max.
// A fixed dt is accepted up to the stability bound 2 / w_max.
#include <string>

namespace sipdem {

struct TimeStepInputs {
  double host_mass;      // M, kg
  double host_inertia;   // I, kg m^2
  double reach;          // bounding radius of the host, m
  int per_side;          // sub-spheres along one side (1 for a circle)
  double k_c;            // N/m
  double zeta;           // damping ratio of particle-particle contacts
};

struct TimeStepLimits {
  double contact_time;      // t_c of one pair, s
  double contact_limit;     // t_c / 25, s
  double w_max;             // stiffest mode, rad/s
  double stiffest_limit;    // 0.3 / w_max, s
  double stability_limit;   // 2 / w_max, s
  double dt;                // the chosen step, s
  std::string reason;       // which limit won, in words
};

TimeStepLimits time_step_limits(const TimeStepInputs& in);

}  // namespace sipdem
