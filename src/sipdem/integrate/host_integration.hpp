#pragma once
// Velocity-Verlet stages for the hosts (eq. 5-6): kick V += (dt/2) F/M, Omega += (dt/2) T/I;
// drift X += dt V, phi += dt Omega. A step is kick(dt/2), drift(dt), forces, kick(dt/2);
// the first two run as one pass over the hosts (one parallel loop less per step, the
// same arithmetic). Each thread takes the hosts of its contact-stage range (`host_work`,
// the neighbour list's; work_split.hpp), whose forces it summed and whose poses it reads.
#include <cstdint>
#include <vector>

#include "sipdem/world/world.hpp"

namespace sipdem {

void kick_hosts(Hosts& h, double half_dt, const std::vector<int64_t>& host_work);
void kick_drift_hosts(Hosts& h, double half_dt, double dt, const std::vector<int64_t>& host_work);

}  // namespace sipdem
