#include "sipdem/integrate/host_integration.hpp"

#include <cmath>

#include "sipdem/neighbor/work_split.hpp"

namespace sipdem {

HostDisplacement kick_drift_hosts(Hosts& h, double half_dt, double dt, const NeighborList& list, HostRotations& rot) {
  const long n = static_cast<long>(h.size());
  rot.cos.resize(h.size());
  rot.sin.resize(h.size());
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
      const double c = std::cos(h.angle[i]), s = std::sin(h.angle[i]);  // one sincos call
      rot.cos[i] = c;
      rot.sin[i] = s;
      moved.add(h, list, i);
    }
  }
  return moved;
}

}  // namespace sipdem
