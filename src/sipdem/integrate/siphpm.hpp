#pragma once
// The SIPHPM sub-sphere stage (paper eq. 4, 7): every sub-sphere is its own particle of
// mass m_p, held to its anchor on the host border by the damped restoring spring.
// Hosts still move by eq. 5-6 with the contact forces on their sub-spheres (the contact
// and gather stages are shared with `rigid`).
//
// This update, in integrate/siphpm.cpp, is the optimised form of eq. 4 and 7 (free
// responses, ForcedStepMap, PackedVec2); integrate/siphpm_reference.hpp is the plain form
// for one sub-sphere that tests/test_siphpm_reference.cpp checks it against.
//
// Eq. 8 (the sub-sphere spin) is not integrated: by design the tangential slip at a
// contact is taken from the host spin plus the sub-sphere's deviation rate, never from
// a free sub-sphere spin (free spins would act as ball bearings and friction would
// vanish), so the spin would feed nothing.
//
// Sub-spheres no contact force has reached lately, by superposition. In the anchor frame
// eq. 7 is a linear oscillator, m_p dzeta'' + eta_r dzeta' + k_r dzeta = F_{i,m} + m_p
// (g - a_anchor), and for a sub-sphere with no contact force the drive m_p (g -
// a_anchor(s)) is affine in its body-frame offset s, with coefficients set by its host's
// motion. So its deviation is its host's free response at s (FreeResponse, world.hpp:
// one affine map per host, advanced once per step by the same exact update, with its
// shape's m_p, k_r and eta_r) plus an
// offset y that obeys the unforced oscillator: y(t + dt) = Phi(dt) y(t), Phi the exact
// propagator, which the restoring damping drives to zero within a few steps (by a
// factor of about 200 a step at the auto parameters: w_r dt = 6, critical damping).
// Only the sub-spheres with an offset, the perturbed ones, are updated one by one: a
// sub-sphere becomes perturbed in the contact stage that first gives it a force, with
// y = 0 (its deviation is then exactly the free response), and leaves once its force is
// gone and its offset has died below 1e-24 of its diameter (then set to zero: the one
// change to what stepping every sub-sphere would give, eight orders of magnitude below
// the round-off of any position). The others are
// placed from their host's free frame (physics/free_motion.hpp) as rigid sub-spheres are
// from their host's pose. Most sub-spheres of a bed touch nothing; a step costs one map
// per host plus an update per perturbed sub-sphere. This needs the exact integrator and no
// reaction (with restoring_reaction the host feels every sub-sphere's R, and with the
// explicit integrator the propagator is not Phi): otherwise the free response stays
// zero, y is the deviation itself, and every sub-sphere is perturbed.
#include <array>
#include <vector>

#include "sipdem/geometry/packed_vec2.hpp"
#include "sipdem/neighbor/work_split.hpp"
#include "sipdem/physics/free_motion.hpp"
#include "sipdem/physics/restoring_spring.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

enum class RestoringIntegrator {
  exact,     // exact damped-oscillator solution over the step (stable at any dt)
  explicit_, // symplectic Euler of eq. 7 (reference; needs dt well below 2 / w_r)
};

// The contact force on a sub-sphere is linearised for up to this many touching contacts
// (K = k_r + n k_c); more count as this many.
inline constexpr int max_linearised_touching = 8;

// The sub-spheres of one host shape: their mass and the restoring spring to the anchor (eq. 4, 7).
struct RestoringSpring {
  double m_p = 0.0;      // sub-sphere mass, kg
  double k_r = 0.0;      // restoring stiffness, N/m
  double eta_r = 0.0;    // restoring damping, N s/m

  bool operator==(const RestoringSpring&) const = default;
};

struct SiphpmParams {
  // by World::shapes index: a host's sub-spheres take its shape's (a mixture or a size
  // distribution has one shape per species or per particle)
  std::vector<RestoringSpring> springs;
  double k_c = 0.0;      // contact stiffness, for the linearisation of the drive, N/m
  bool reaction = false; // restoring_reaction: the host receives -R (conserves momentum)
  RestoringIntegrator integrator = RestoringIntegrator::exact;
  bool step_all = false; // step every sub-sphere by its whole deviation, every step: the
                         // reference the free response is checked against (tests)
};

// For n touching contacts, K = k_r + n k_c (the linearised drive, restoring_spring.hpp)
// and the exact propagator of m_p y'' + eta_r y' + K y = 0 over dt, each coefficient in
// both lanes: a sub-sphere looks them up by its n and uses them as they are.
struct Linearised {
  PackedVec2 a, b, c, d;  // the propagator (OscillatorStep)
  PackedVec2 inv_k;       // 1 / K: no division per sub-sphere
  PackedVec2 k_lin;       // n k_c
  // advance_one's step as a linear map of (F_{i,m}, dzeta, dzeta_dot) (ForcedStepMap):
  PackedVec2 e, beta;     // (1 - a) / K, e n k_c + a: dzeta' = e (F + ...) + beta dzeta + b dzeta_dot
  PackedVec2 mu, gamma;   // -c / K, c + mu n k_c:    dzeta_dot' = mu (F + ...) + gamma dzeta + d dzeta_dot
};
using Propagators = std::array<Linearised, max_linearised_touching + 1>;  // by touching count

// Each shape's propagators over dt, formed again only when dt, k_c or a spring changes
// (a size distribution has a shape per particle; derived, not saved).
struct RestoringPropagators {
  double dt = 0.0, k_c = 0.0;
  std::vector<RestoringSpring> springs;
  std::vector<Propagators> by_shape;
};

// Whether the hosts' free responses are advanced (the exact integrator without the
// reaction); otherwise they stay zero and each offset y is the whole deviation.
bool uses_free_response(const SiphpmParams& p);
// Whether every sub-sphere is treated as perturbed, every step (no free response, or step_all).
bool steps_every_subsphere(const SiphpmParams& p);

// Advances every host's free response and the offset of every perturbed sub-sphere over
// dt, stores their placement offsets, and fills `free.frames` for the contact stage.
// Call after the hosts drifted (poses at t + dt, `rot` their rotations, velocities at
// the half step); uses the contact forces of the sub-spheres and the forces of the hosts
// from the end of the previous step as the frozen drive, and clears the sub-sphere sums
// it read (the contact stage refills them from zero). Drops from `free.perturbed` the
// sub-spheres whose offset has died out. With the reaction on, fills `reaction` (and the
// sub-spheres' prev_vx, prev_vy). Returns a bound on the largest |dzeta| (the largest
// itself over the sub-spheres that advance_one steps, the explicit integrator's and the
// reaction's).
// `cache` holds each shape's propagators between calls. Each thread takes the hosts of the
// contact stage's range (`host_work`, the neighbour list's; work_split.hpp).
double advance_subspheres_siphpm(World& w, FreeMotion& free, const HostRotations& rot, const SiphpmParams& p,
                                 double dt, RestoringReaction& reaction, RestoringPropagators& cache,
                                 const HostWork& host_work);

// Lists each host's perturbed sub-spheres from their flags (all of them flagged first where
// steps_every_subsphere): at every neighbour-list build, after which sub-spheres may
// have been renumbered, and after a checkpoint is read.
void index_perturbed_subspheres(World& w, const SiphpmParams& p, PerturbedSubSpheres& out);

// Every host's free frame from its current pose, velocities and free response.
void compute_free_frames(const World& w, const HostRotations& rot, FreeFrames& out);

struct Deviation {
  Vec2 z, zv;  // dzeta, m; dzeta_dot, m/s
};

// The deviation of sub-sphere m now: its host's free response at its offset plus its own.
Deviation deviation_of(const World& w, size_t m);

// Places every sub-sphere at its anchor plus its deviation, with the anchor's velocity
// plus the deviation's rate, by the contact stage's own arithmetic (from each host's free
// frame, computed here from its current state): sync_subspheres under siphpm.
void place_subspheres_siphpm(World& w);

// How far the sub-spheres stand off their anchors on the border (zero under rigid).
struct SkinDeviation {
  double max = 0.0;   // largest |dzeta|, m
  double mean = 0.0;  // mean |dzeta|, m
};
SkinDeviation skin_deviation(const World& w);

}  // namespace sipdem
