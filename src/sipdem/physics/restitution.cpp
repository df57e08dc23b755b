#include "sipdem/physics/restitution.hpp"

#include <algorithm>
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

// Overdamped (zeta >= 1): delta(t) = (v0/s) exp(-zeta t) sinh(s t), s = sqrt(zeta^2 - 1), and
// the force vanishes at tanh(s t) = 2 zeta s / (2 zeta^2 - 1), i.e. s t_c = 2 acosh(zeta);
// there cosh(s t) - (zeta/s) sinh(s t) = -1, so e = exp(-zeta t_c) (w0 = 1). This is the
// continuation of the underdamped branch through zeta = 1 (t_c = 2, e = exp(-2)); without
// it restitutions below exp(-2) = 0.135 cannot be reached.
double overdamped_contact_time(double zeta) {
  const double s = std::sqrt((zeta - 1.0) * (zeta + 1.0));
  return s > 0.0 ? 2.0 * std::acosh(zeta) / s : 2.0;
}

// Upper end of the original (underdamped) bisection bracket, kept so that every e it
// could reach (e >= 0.13533546) gets the very same zeta, bit for bit.
constexpr double underdamped_bracket = 0.999999;
}  // namespace

double restitution_for_damping_ratio(double zeta) {
  if (zeta >= 1.0) return std::exp(-zeta * overdamped_contact_time(zeta));
  const double w = std::sqrt(1.0 - zeta * zeta);
  const double phase = contact_phase(zeta);
  return std::exp(-zeta * phase / w) * std::abs(std::cos(phase) - zeta / w * std::sin(phase));
}

double damping_ratio_for_restitution(double e) {
  if (e >= 1.0) return 0.0;
  // e(zeta) falls monotonically from 1 at zeta = 0; bisection to machine precision.
  double lo = 0.0, hi = underdamped_bracket;
  if (restitution_for_damping_ratio(hi) > e) {  // e < exp(-2): overdamped, widen the bracket
    lo = hi;
    while (restitution_for_damping_ratio(hi) > e && hi < 1e12) hi *= 2.0;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_for_damping_ratio(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double contact_time(double k, double m_eff, double zeta) {
  const double w0 = std::sqrt(k / m_eff);
  if (zeta >= 1.0) return overdamped_contact_time(zeta) / w0;
  return contact_phase(zeta) / (w0 * std::sqrt(1.0 - zeta * zeta));
}

double dashpot_for(double k, double m_eff, double zeta) { return 2.0 * zeta * std::sqrt(k * m_eff); }

}  // namespace sipdem
