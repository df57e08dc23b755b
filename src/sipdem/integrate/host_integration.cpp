#include "sipdem/integrate/host_integration.hpp"

#include <cmath>

#include "sipdem/neighbor/work_split.hpp"

namespace sipdem {

HostDisplacement kick_drift_hosts(Hosts& h, double half_dt, double dt, NeighborList& list, HostRotations& rot) {
  const long n = static_cast<long>(h.size());
  size_host_rotations(rot, h.size());
  const bool listed = list.x_ref.size() == h.size();  // else a rebuild is due whatever the poses
  const bool travel = list.host_travel.size() == h.size();
  HostDisplacement moved;
#pragma omp parallel reduction(merge : moved)
  {
    const HostRange range = thread_work_range(list.host_work, n);
    for (long il = range.begin; il < range.end; ++il) {
      const size_t i = static_cast<size_t>(il);
      kick_host(h, i, half_dt);
      h.x[i] += dt * h.vx[i];
      h.y[i] += dt * h.vy[i];
      h.angle[i] += dt * h.omega[i];
      store_host_rotation(h, i, rot);
      if (listed) moved.add(h, list, i);
      // |dX| <= |dx| + |dy|, and a turn moves a point at lever s by at most s |dphi|
      if (travel)
        list.host_travel[i] += dt * (std::abs(h.vx[i]) + std::abs(h.vy[i]) + h.reach[i] * std::abs(h.omega[i]));
    }
  }
  moved.poses_listed = listed;
  return moved;
}

}  // namespace sipdem
