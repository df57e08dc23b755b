#include "sipdem/integrate/time_step.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "sipdem/physics/restitution.hpp"

namespace sipdem {

double damped_stability_bound(double w, double z) { return (2.0 / w) * (std::sqrt(1.0 + z * z) - z); }

TimeStepLimits time_step_limits(const TimeStepInputs& in) {
  TimeStepLimits l;
  l.contact_time = contact_time(in.k_c, 0.5 * in.host_mass, in.zeta);
  l.contact_limit = l.contact_time / 25.0;
  const int per_side = std::max(1, in.per_side);
  const double face = 2.0 * per_side / in.host_mass;
  const double lever = 2.0 * (1.0 / in.host_mass + in.reach * in.reach / in.host_inertia);
  l.w_max = std::sqrt(in.k_c * std::max(face, lever));
  l.stiffest_limit = 0.3 / l.w_max;

  const double z_face = in.per_host_pair_damping ? in.zeta : std::sqrt(static_cast<double>(per_side)) * in.zeta;
  const double z_lever = in.zeta * std::sqrt(0.5 * in.host_mass * lever);
  const double b_face = damped_stability_bound(std::sqrt(in.k_c * face), z_face);
  const double b_lever = damped_stability_bound(std::sqrt(in.k_c * lever), z_lever);
  l.stability_limit = std::min(b_face, b_lever);
  const std::string face_pairs =
      !in.spheropolygon ? fmt::format("{} sub-sphere pairs of a face", per_side)
      : per_side > 2    ? fmt::format("the {} contacts of a concave spheropolygon's arm in a notch", per_side)
                        : fmt::format("the {} contacts of a spheropolygon face", per_side);
  const std::string one_contact = in.spheropolygon ? "one spheropolygon contact" : "one sub-sphere pair";
  l.stability_mode = b_face <= b_lever ? fmt::format("{}, damping ratio {:.3g}", face_pairs, z_face)
                                       : fmt::format("a vertex contact at full lever arm, damping ratio {:.3g}", z_lever);
  l.damped_limit = 0.5 * l.stability_limit;

  l.dt = std::min({l.contact_limit, l.stiffest_limit, l.damped_limit});
  if (l.dt == l.contact_limit) {
    l.reason = fmt::format("contact time t_c = {:.3g} s of {}, resolved by 25 steps", l.contact_time, one_contact);
  } else if (l.dt == l.stiffest_limit) {
    l.reason = fmt::format("stiffest contact mode w_max = {:.3g} rad/s ({}), dt = 0.3 / w_max", l.w_max,
                           face < lever ? std::string("a vertex contact at full lever arm")
                           : in.spheropolygon ? face_pairs + " in parallel"
                                              : fmt::format("{} sub-spheres of a face in parallel", in.per_side));
  } else {
    l.reason = fmt::format("damped stability bound {:.3g} s of {}, dt = half of it", l.stability_limit,
                           l.stability_mode);
  }
  if (in.m_p > 0.0) {
    const double w_p = std::sqrt((in.k_r + per_side * in.k_c) / in.m_p);
    l.restoring_period = 2.0 * M_PI * std::sqrt(in.m_p / in.k_r);
    l.restoring_limit = 0.3 / w_p;
    if (in.restoring_binds) {
      if (2.0 / w_p < l.stability_limit) {
        l.stability_limit = 2.0 / w_p;
        l.stability_mode = "the explicit restoring spring, 2 / w_p";
      }
      if (l.restoring_limit < l.dt) {
        l.dt = l.restoring_limit;
        l.reason = fmt::format("restoring spring of the sub-spheres, explicit: w_p = {:.3g} rad/s (period {:.3g} s), "
                               "dt = 0.3 / w_p",
                               w_p, 2.0 * M_PI / w_p);
      }
    } else {
      l.reason += fmt::format("; the restoring period {:.3g} s is integrated exactly and does not limit dt",
                              l.restoring_period);
    }
  }
  return l;
}

}  // namespace sipdem
