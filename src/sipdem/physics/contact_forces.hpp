#pragma once
// The contact stage of a step: eq. 1-3 for every listed sub-sphere pair and
// sub-sphere-wall pair, then the sums of eq. 2 and eq. 5-6 onto sub-spheres and hosts.
//
// A pair (i, j) with i < j is computed once, by the thread that owns row i: it adds its
// force to i's running sum and writes the reaction on j into the pair's own slot. The
// gather then adds to each sub-sphere the slots where it is j, in list order. No atomics,
// and the sums do not depend on how the work was split between threads.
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

// Reactions on the j side of each pair, from the last contact stage.
struct PairForces {
  std::vector<double> fx, fy;    // force on j, N
  std::vector<double> tj;        // its moment about j's centre, N m
};

struct ContactStats {
  int64_t contacts = 0;      // touching sub-sphere pairs (particle-particle)
  int64_t wall_contacts = 0; // touching sub-sphere-wall pairs
  double max_overlap = 0.0;  // m
};

// Computes every pair force at the sub-spheres' current positions and velocities, and
// the i-side and wall sums into subs.fx, fy, torque (completed by the gather); the
// contact-point velocity is the sub-sphere velocity plus the host spin times the lever
// from the sub-sphere centre (never a free sub-sphere spin: that would make the
// sub-spheres ball bearings and friction would vanish).
void compute_contact_forces(World& w, NeighborList& list, const ContactModel& model, double dt,
                            PairForces& out);

// Completes each sub-sphere's force F_{i,m} with the reactions where it is the j side,
// and sums the right-hand sides of eq. 5-6: host force = sum of its sub-sphere forces
// + M g, torque = sum of r_{i,m} x F_{i,m} plus the sub-spheres' own moments (eq. 2 with
// the true contact point). `drag` adds -c V and -c (I/M) Omega (used only while filling).
// With `restoring_reaction` (siphpm), each host also receives -R of its sub-spheres at
// their anchors, so the restoring springs conserve momentum. Also completes
// subs.touching, the count of touching contacts of each sub-sphere.
void gather_forces(World& w, const NeighborList& list, const PairForces& pf, double drag, bool restoring_reaction);

// Counts and the largest overlap of the current configuration (serial, for series rows).
ContactStats contact_stats(const World& w, const NeighborList& list);

}  // namespace sipdem
