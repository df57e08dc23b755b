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
//
// Sub-spheres out of contact reach, by superposition. In the anchor frame eq. 7 is a
// linear oscillator, m_p dzeta'' + eta_r dzeta' + k_r dzeta = F_{i,m} + m_p (g - a_anchor),
// and for a sub-sphere with no contact force the drive m_p (g - a_anchor(s)) is affine in
// its body-frame offset s, with coefficients set by its host's motion. So the deviation
// of such a sub-sphere is its host's free response at s (FreeResponse, world.hpp: one
// affine map per host, advanced once per step by the same exact update) plus an offset
// that obeys the unforced oscillator, y(t) = Phi(t - since) y(since), Phi the exact
// propagator. Only the sub-spheres in the neighbour list's forced set (a pair on either
// side, or a wall) can feel a contact force before the next build; they alone are
// stepped one by one. At each build, one that leaves the set is converted to its offset,
// one that enters it gets back its deviation, and the other offsets are carried to the
// build's time (since): exactly (in exact arithmetic; to round-off in floating point)
// what stepping it all along would have given, at a cost per step of one map per host
// instead of an update per sub-sphere. Most sub-spheres of a bed are out of reach of
// anything. This needs the exact integrator and no reaction
// (with restoring_reaction the host feels every sub-sphere's R, and with the explicit
// integrator the propagator is not Phi): otherwise every sub-sphere is stepped.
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
  bool step_all = false; // step every sub-sphere, also out of contact reach: the reference
                         // the free response is checked against (tests, benchmarks)
};

// Whether sub-spheres out of contact reach are kept as offsets from their host's free
// response (the exact integrator without the reaction, unless step_all); otherwise every
// one is stepped.
bool uses_free_response(const SiphpmParams& p);

// Advances the deviation of every sub-sphere over dt (its position and velocity are
// then anchor + dzeta and u_m + dzeta_dot; sync_subspheres writes them out). Call after
// the hosts drifted (poses at t + dt, `rot` their rotations, velocities at the half
// step); uses the contact forces of the sub-spheres and the forces of the hosts from the
// end of the previous step as the frozen drive, and clears the sub-sphere sums it read
// (the contact stage refills them from zero). `list` is the current neighbour list,
// whose forced set is the stepped set (assign_stepped_subspheres). With the reaction
// on, fills `reaction` (and the sub-spheres' prev_vx, prev_vy). Returns a bound on the
// largest |dzeta| (the largest itself over the stepped sub-spheres).
double advance_subspheres_siphpm(World& w, const NeighborList& list, const HostRotations& rot, const SiphpmParams& p,
                                 double dt, RestoringReaction& reaction);

// After a neighbour-list build at time w.time: makes the stepped set the list's forced
// set, converting the sub-spheres that leave it to offsets and restoring the deviation
// of those that enter it, carries the other offsets to w.time, and bounds each host's
// offsets (where the free response is not used, every sub-sphere is stepped). Zeroes
// the force sums outside the forced set: the contact stage writes those of the set alone
// (a build between steps, after removals, may drop a sub-sphere that still holds sums).
void assign_stepped_subspheres(World& w, const NeighborList& list, const SiphpmParams& p);

struct Deviation {
  Vec2 z, zv;  // dzeta, m; dzeta_dot, m/s
};

// The unforced propagator Phi(now - since) that carries an offset taken at `since` to
// `now`. One per thread: it keeps the last one (every host's offsets are carried to the
// time of the last build, so all share it).
class OffsetPropagator {
 public:
  OffsetPropagator(const SiphpmParams& p, double now);
  const OscillatorStep& since(double t);

 private:
  double w2_, beta_, now_;
  double since_ = -1.0;  // times are never negative
  OscillatorStep phi_{};
};

// Reads the deviation of any sub-sphere at time w.time, however it is kept (one per thread).
class DeviationReader {
 public:
  DeviationReader(const World& w, const SiphpmParams& p);
  Deviation operator()(size_t m);

 private:
  const World& w_;
  OffsetPropagator offsets_;
};

// Places every sub-sphere at its anchor plus its deviation, with the anchor's velocity
// plus the deviation's rate (place_subspheres_rigidly, then dzeta and dzeta_dot, host by
// host): sync_subspheres under siphpm. With `carry_offsets` (at a neighbour-list build)
// the offsets of the sub-spheres not stepped are also stored carried to w.time, and
// their host's since becomes w.time, so assign_stepped_subspheres takes them as they are
// instead of carrying each again. Only at builds: carrying in two hops instead of one
// changes the last bits, and output must not change the trajectory.
void place_subspheres_siphpm(World& w, const SiphpmParams& p, bool carry_offsets);

// How far the sub-spheres stand off their anchors on the border (zero under rigid).
struct SkinDeviation {
  double max = 0.0;   // largest |dzeta|, m
  double mean = 0.0;  // mean |dzeta|, m
};
SkinDeviation skin_deviation(const World& w, const SiphpmParams& p);

}  // namespace sipdem
