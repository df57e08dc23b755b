#pragma once
// The contact stage of a step: eq. 1-3 for every listed sub-sphere pair and
// sub-sphere-wall pair, summed onto the hosts by eq. 2 and 5-6 (and, for siphpm, onto
// the sub-spheres themselves, the F_{i,m} of eq. 7).
//
// The loop runs over hosts. A pair (i, j) of sub-spheres, i < j, is computed once, by
// the thread that owns i's host: it adds the force to that host's running sums and
// writes the reaction on j's host (force and torque about j's centroid) into the pair's
// own slot. The gather then adds to each host the slots where one of its sub-spheres is
// j, in list order. No atomics, and the sums do not depend on how the work was split
// between threads.
#include <cstdint>
#include <vector>

#include "sipdem/neighbor/neighbor_list.hpp"
#include "sipdem/physics/contact_law.hpp"
#include "sipdem/physics/free_motion.hpp"
#include "sipdem/physics/restoring_spring.hpp"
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
  Damping damping = Damping::per_subsphere_pair;
  // Mixtures: the friction of each pair of species (HostShape::species), row-major over
  // `species` of them; empty: mu for every pair.
  std::vector<double> pair_mu{};
  int32_t species = 1;
};

// The friction of a pair of hosts: mu, or their species pair's.
inline double pair_friction(const ContactModel& m, const World& w, size_t hi, size_t hj) {
  if (m.pair_mu.empty()) return m.mu;
  const auto species = [&](size_t h) { return static_cast<size_t>(w.shapes[static_cast<size_t>(w.hosts.shape[h])].species); };
  return m.pair_mu[species(hi) * static_cast<size_t>(m.species) + species(hj)];
}


// Reactions on the j side of each pair, from the last contact stage.
struct PairForces {
  std::vector<uint8_t> active;   // 1 where the pair touched with a non-zero force; else the slots are stale
  std::vector<double> fx, fy;    // force on j, N
  std::vector<double> t_host;    // its torque about j's host centroid, N m
};

// What one contact stage saw (integer counts and a maximum: the same for any thread count).
struct ContactStats {
  int64_t contacts = 0;      // touching sub-sphere pairs (particle-particle)
  int64_t wall_contacts = 0; // touching sub-sphere-wall pairs
  double max_overlap = 0.0;  // m
};

// Computes every pair force at the sub-spheres' current positions and velocities
// (slaved ones from the host poses, `rot` the rotations of the current angles; free ones,
// given `free`, from the free frames the siphpm update filled and their placement
// offsets; neither reads w.subs.x, y, vx, vy) and sums the right-hand sides of eq. 5-6
// into hosts.fx, fy, torque: the contact forces on the host's sub-spheres, their torques
// r x F about the centroid with the lever to the contact point (eq. 2), plus M g, and
// `drag` (-c V, -c (I/M) Omega; filling only); with closing_half_dt > 0 each host then
// takes its half kick (kick_host, host_integration.hpp), the last stage of a step, as
// soon as its sums are whole. The force sums of free sub-spheres must
// be zero on entry, as the siphpm update leaves them, and are filled here; a free
// sub-sphere given its first force is flagged perturbed and added to free->perturbed.
// The slip velocity at a contact is the sub-sphere's velocity plus the host spin times
// the lever from the sub-sphere centre, never a free sub-sphere spin (that would make
// the sub-spheres ball bearings, and friction would vanish). With a `reaction` (siphpm,
// restoring_reaction) each host also receives -R of its sub-spheres at their anchors,
// so the restoring springs conserve momentum.
// Returns the touching pairs and the largest overlap of this configuration.
ContactStats compute_contact_forces(World& w, NeighborList& list, const HostRotations& rot, const ContactModel& model,
                                    double dt, double drag, double closing_half_dt, FreeMotion* free,
                                    const RestoringReaction* reaction, PairForces& out);

// The gather of a stage whose sub-spheres are slaved: adds to each host the reactions of
// the active pairs where one of its sub-spheres is the j side, in list order, plus M g and
// `drag`, onto the host sums the stage wrote; then the closing half kick if closing_half_dt > 0.
void gather_slaved_reactions(World& w, NeighborList& list, const PairForces& pf, double drag,
                             double closing_half_dt);

}  // namespace sipdem
