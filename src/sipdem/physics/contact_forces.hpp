#pragma once
// The contact stage of a step: eq. 1-3 for every listed sub-sphere pair and
// sub-sphere-wall pair, then the sums of eq. 2 and eq. 5-6 onto sub-spheres and hosts.
//
// Each pair writes its force into its own slot (parallel, no atomics); the gather then
// sums the slots of each sub-sphere in list order, so the result does not depend on how
// the work was split between threads.
#include <cstdint>
#include <vector>

#include "sipdem/neighbor/neighbor_list.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

// Coefficients of eq. 1-3. Dashpots follow from the damping ratio and each pair's
// effective host mass, eta = 2 zeta sqrt(k m_eff), so the restitution is the configured
// one whatever the host masses (restitution.hpp).
struct ContactModel {
  double k_n = 2500.0;        // N/m, normal k_c
  double k_t = 2500.0;        // N/m, tangential spring
  double zeta = 0.0;          // damping ratio of particle-particle contacts
  double zeta_wall = 0.0;     // damping ratio of particle-wall contacts
  double mu = 0.5;            // particle-particle friction
};

// Per-pair results of the last contact stage.
struct PairForces {
  std::vector<double> fx, fy;    // force on the i side, N (j gets the negative)
  std::vector<double> ti, tj;    // moment about the i and j centres, N m
  std::vector<double> wfx, wfy, wt;  // per sub-sphere-wall pair: force and moment on the sub-sphere
};

struct ContactStats {
  int64_t contacts = 0;      // touching sub-sphere pairs (particle-particle)
  int64_t wall_contacts = 0; // touching sub-sphere-wall pairs
  double max_overlap = 0.0;  // m
};

// Computes every pair force at the sub-spheres' current positions and velocities; the
// contact-point velocity is the sub-sphere velocity plus the host spin times the lever
// from the sub-sphere centre (never a free sub-sphere spin: that would make the
// sub-spheres ball bearings and friction would vanish).
void compute_contact_forces(const World& w, NeighborList& list, const ContactModel& model, double dt,
                            PairForces& out);

// Sums the pair forces onto each sub-sphere (subs.fx, fy, torque about its centre).
void gather_subsphere_forces(World& w, const NeighborList& list, const PairForces& pf);

// Eq. 5-6 right-hand sides: host force = sum of its sub-sphere forces + M g, torque =
// sum of r_{i,m} x F_{i,m} plus the sub-spheres' own moments (eq. 2 with the true
// contact point). `drag` adds -c V and -c (I/M) Omega (used only while filling).
void gather_host_forces(World& w, double drag);

// Counts and the largest overlap of the current configuration (serial, for series rows).
ContactStats contact_stats(const World& w, const NeighborList& list);

}  // namespace sipdem
