#include "sipdem/integrate/host_integration.hpp"

#include "sipdem/neighbor/work_split.hpp"

namespace sipdem {

namespace {
// The half kick of host i: V += (dt/2) F/M, Omega += (dt/2) T/I.
inline void kick_host(Hosts& h, size_t i, double half_dt) {
  h.vx[i] += half_dt * h.fx[i] * h.inv_mass[i];
  h.vy[i] += half_dt * h.fy[i] * h.inv_mass[i];
  h.omega[i] += half_dt * h.torque[i] * h.inv_inertia[i];
}
}  // namespace

void kick_hosts(Hosts& h, double half_dt, const std::vector<int64_t>& host_work) {
  const long n = static_cast<long>(h.size());
#pragma omp parallel
  {
    const HostRange range = thread_work_range(host_work, n);
    for (long il = range.begin; il < range.end; ++il) kick_host(h, static_cast<size_t>(il), half_dt);
  }
}

void kick_drift_hosts(Hosts& h, double half_dt, double dt, const std::vector<int64_t>& host_work) {
  const long n = static_cast<long>(h.size());
#pragma omp parallel
  {
    const HostRange range = thread_work_range(host_work, n);
    for (long il = range.begin; il < range.end; ++il) {
      const size_t i = static_cast<size_t>(il);
      kick_host(h, i, half_dt);
      h.x[i] += dt * h.vx[i];
      h.y[i] += dt * h.vy[i];
      h.angle[i] += dt * h.omega[i];
    }
  }
}

}  // namespace sipdem
