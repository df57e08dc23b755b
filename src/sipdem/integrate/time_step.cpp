#include "sipdem/integrate/time_step.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "sipdem/physics/restitution.hpp"

namespace sipdem {

TimeStepLimits time_step_limits(const TimeStepInputs& in) {
  TimeStepLimits l;
  l.contact_time = contact_time(in.k_c, 0.5 * in.host_mass, in.zeta);
  l.contact_limit = l.contact_time / 25.0;
  const double face = 2.0 * std::max(1, in.per_side) / in.host_mass;
  const double lever = 2.0 * (1.0 / in.host_mass + in.reach * in.reach / in.host_inertia);
  l.w_max = std::sqrt(in.k_c * std::max(face, lever));
  l.stiffest_limit = 0.3 / l.w_max;
  l.stability_limit = 2.0 / l.w_max;
  if (l.contact_limit <= l.stiffest_limit) {
    l.dt = l.contact_limit;
    l.reason = fmt::format("contact time t_c = {:.3g} s of one sub-sphere pair, resolved by 25 steps", l.contact_time);
  } else {
    l.dt = l.stiffest_limit;
    l.reason = fmt::format("stiffest contact mode w_max = {:.3g} rad/s ({}), dt = 0.3 / w_max", l.w_max,
                           face >= lever ? fmt::format("{} sub-spheres of a face in parallel", in.per_side)
                                         : std::string("a vertex contact at full lever arm"));
  }
  if (in.m_p > 0.0) {
    const double w_p = std::sqrt((in.k_r + std::max(1, in.per_side) * in.k_c) / in.m_p);
    l.restoring_period = 2.0 * M_PI * std::sqrt(in.m_p / in.k_r);
    l.restoring_limit = 0.3 / w_p;
    if (in.restoring_binds) {
      l.stability_limit = std::min(l.stability_limit, 2.0 / w_p);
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
