#include "sipdem/physics/restitution.hpp"

#include <cmath>
#include <numbers>

namespace sipdem {

namespace {
// Phase w t_c at which the no-tension force first vanishes, for w0 = 1.
// F/m = (w0^2 - 2 beta^2) sin(w t) + 2 beta w cos(w t), zero at w t = pi - atan2(2 beta w, w0^2 - 2 beta^2).
double contact_phase(double zeta) {
  const double w = std::sqrt(1.0 - zeta * zeta);
  return std::numbers::pi - std::atan2(2.0 * zeta * w, 1.0 - 2.0 * zeta * zeta);
}
}  // namespace

double restitution_for_damping_ratio(double zeta) {
  const double w = std::sqrt(1.0 - zeta * zeta);
  const double phase = contact_phase(zeta);
  return std::exp(-zeta * phase / w) * std::abs(std::cos(phase) - zeta / w * std::sin(phase));
}

double damping_ratio_for_restitution(double e) {
  if (e >= 1.0) return 0.0;
  // e(zeta) falls monotonically from 1 at zeta = 0; bisection to machine precision.
  double lo = 0.0, hi = 0.999999;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_for_damping_ratio(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double contact_time(double k, double m_eff, double zeta) {
  const double w0 = std::sqrt(k / m_eff);
  return contact_phase(zeta) / (w0 * std::sqrt(1.0 - zeta * zeta));
}

double dashpot_for(double k, double m_eff, double zeta) { return 2.0 * zeta * std::sqrt(k * m_eff); }

}  // namespace sipdem
