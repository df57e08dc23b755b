#include "sipdem/measure/bed.hpp"

#include <algorithm>
#include <cmath>

namespace sipdem {

BedState bed_state(const Hosts& h, double y_floor) {
  BedState s;
  std::vector<double> heights;
  heights.reserve(h.size());
  double mass = 0.0, reach = 0.0;
  for (size_t i = 0; i < h.size(); ++i) {
    if (h.y[i] < y_floor) continue;
    const double inertia = 1.0 / h.inv_inertia[i];
    s.kinetic_energy += 0.5 * h.mass[i] * (h.vx[i] * h.vx[i] + h.vy[i] * h.vy[i]) + 0.5 * inertia * h.omega[i] * h.omega[i];
    mass += h.mass[i];
    reach += h.reach[i];
    heights.push_back(h.y[i]);
  }
  s.hosts = static_cast<int>(heights.size());
  if (s.hosts == 0) return s;
  s.rms_speed = std::sqrt(2.0 * s.kinetic_energy / mass);
  const size_t q = static_cast<size_t>(0.98 * (heights.size() - 1));
  std::nth_element(heights.begin(), heights.begin() + static_cast<long>(q), heights.end());
  s.surface = heights[q] + reach / s.hosts;
  return s;
}

}  // namespace sipdem
