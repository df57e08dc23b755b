#include "sipdem/integrate/host_integration.hpp"

namespace sipdem {

void kick_hosts(Hosts& h, double half_dt) {
  const long n = static_cast<long>(h.size());
#pragma omp parallel for schedule(static)
  for (long il = 0; il < n; ++il) {
    const size_t i = static_cast<size_t>(il);
    h.vx[i] += half_dt * h.fx[i] * h.inv_mass[i];
    h.vy[i] += half_dt * h.fy[i] * h.inv_mass[i];
    h.omega[i] += half_dt * h.torque[i] * h.inv_inertia[i];
  }
}

void kick_drift_hosts(Hosts& h, double half_dt, double dt) {
  const long n = static_cast<long>(h.size());
#pragma omp parallel for schedule(static)
  for (long il = 0; il < n; ++il) {
    const size_t i = static_cast<size_t>(il);
    h.vx[i] += half_dt * h.fx[i] * h.inv_mass[i];
    h.vy[i] += half_dt * h.fy[i] * h.inv_mass[i];
    h.omega[i] += half_dt * h.torque[i] * h.inv_inertia[i];
    h.x[i] += dt * h.vx[i];
    h.y[i] += dt * h.vy[i];
    h.angle[i] += dt * h.omega[i];
  }
}

}  // namespace sipdem
