#pragma once
// Velocity-Verlet stages for the hosts (eq. 5-6): kick V += (dt/2) F/M, Omega += (dt/2) T/I;
// drift X += dt V, phi += dt Omega. A step is kick(dt/2), drift(dt), forces, kick(dt/2).
// The opening kick and drift run as one pass over the hosts that also takes each host's
// rotation and displacement since the list's build; the closing kick runs in the gather
// of the forces (contact_forces.hpp), each as its host's forces are summed.
#include <cstdint>
#include <vector>

#include "sipdem/neighbor/neighbor_list.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

// The half kick of host i: V += (dt/2) F/M, Omega += (dt/2) T/I.
inline void kick_host(Hosts& h, size_t i, double half_dt) {
  h.vx[i] += half_dt * h.fx[i] * h.inv_mass[i];
  h.vy[i] += half_dt * h.fy[i] * h.inv_mass[i];
  h.omega[i] += half_dt * h.torque[i] * h.inv_inertia[i];
}

// The opening half kick and drift of every host, then its rotation (store_host_rotation) into
// `rot`, its displacement since `list`'s build and, where the list keeps them, its travel
// (NeighborList::host_travel). Each thread takes the hosts of its contact-stage range
// (`list.host_work`; work_split.hpp).
HostDisplacement kick_drift_hosts(Hosts& h, double half_dt, double dt, NeighborList& list, HostRotations& rot);

}  // namespace sipdem
