#pragma once
// The contact stage of the spheropolygon representation. Each host is its core dilated by
// its rounding (geometry/spheropolygon.hpp) and carries one proxy sub-sphere at its
// centroid whose radius is the reach, so the neighbour list's pairs are host pairs and
// host-wall pairs. For each listed pair the world-frame cores are collided and each
// point of the manifold receives the law of eq. 1-3 (contact_law.hpp), with the slip
// velocity of the hosts' rigid motion at the point and damping per host pair: each of
// the n contacts of a pair has eta = 2 zeta sqrt(k_n m_eff) / sqrt(n), so the host
// contact has the configured restitution whether it is a corner (n = 1) or a face (2).
//
// As in the sub-sphere stage, the thread that owns host i adds the forces to i's sums and
// writes the reactions on its partner j into the pair's slot, which the gather adds in
// list order: the result is the same bit for bit for any thread count.
//
// A pair's manifold is found with A the host of the smaller id (stable across removals
// and re-sorts), so its feature keys and springs (ManifoldHistory, neighbor_list.hpp)
// keep their meaning whatever the hosts' order in memory. A wall is B: a two-vertex core
// of rounding 0.
#include <cstdint>
#include <vector>

#include "sipdem/geometry/spheropolygon.hpp"
#include "sipdem/neighbor/neighbor_list.hpp"
#include "sipdem/physics/contact_forces.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

// Every host's core in the world frame at the current poses: host i's vertices are
// vertex[begin[i]] .. vertex[begin[i + 1] - 1], counter-clockwise.
struct WorldCores {
  std::vector<int32_t> begin;    // n_host + 1
  std::vector<Vec2> vertex;      // m
  std::vector<Vec2> normal;      // m: the outward unit normal of the edge from each vertex (none for a disc)
  std::vector<double> rounding;  // per host, m
  std::vector<double> inradius;  // per host, m (Spheropolygon::inradius)
};

// Host i's placed core, as the collision takes it.
inline PlacedCore placed_core(const WorldCores& c, size_t i) {
  return PlacedCore{c.vertex.data() + c.begin[i], c.normal.data() + c.begin[i], c.begin[i + 1] - c.begin[i],
                    c.rounding[i], c.inradius[i]};
}

// Places every host's core at X_i + R(phi_i) v and turns its edge normals by R(phi_i) (`rot`
// the rotations of the current angles).
void place_cores(const World& w, const HostRotations& rot, WorldCores& out);

// Computes the contact forces of every listed host pair and host-wall pair at the
// current poses (cores placed by place_cores) and sums the right-hand sides of eq. 5-6
// into hosts.fx, fy, torque, with M g and `drag` as compute_contact_forces does.
// The counts of the returned stats are manifold points.
ContactStats compute_spheropolygon_forces(World& w, NeighborList& list, const WorldCores& cores,
                                          const ContactModel& model, double dt, double drag, PairForces& out);

}  // namespace sipdem
