#include "sipdem/scenario/state_guard.hpp"

#include <cmath>

#include <fmt/format.h>

#include "sipdem/scenario/hopper_run.hpp"

namespace sipdem {

namespace {

double speed_limit(const ResolvedCase& c) { return blowup_speed_factor * std::sqrt(2.0 * 9.81 * c.def.hopper.height); }

bool host_ok(const Hosts& h, size_t i, double v_max) {
  const double v2 = h.vx[i] * h.vx[i] + h.vy[i] * h.vy[i];
  return std::isfinite(h.x[i]) && std::isfinite(h.y[i]) && std::isfinite(h.angle[i]) && std::isfinite(h.omega[i]) &&
         std::isfinite(v2) && v2 <= v_max * v_max;
}

bool subs_ok(const World& w, size_t i) {
  const size_t m0 = static_cast<size_t>(w.hosts.sub_begin[i]), m1 = m0 + static_cast<size_t>(w.hosts.sub_count[i]);
  for (size_t m = m0; m < m1; ++m)
    if (!std::isfinite(w.subs.x[m]) || !std::isfinite(w.subs.y[m])) return false;
  return true;
}

std::string causes(const ResolvedCase& c) {
  std::string s = fmt::format(
      "likely causes: dt = {:.3g} s too large (stability limit {:.3g} s), contact stiffness k_c = {:.4g} N/m too low "
      "(overlaps grow until sub-spheres pass through each other), or sub-spheres (d_s = {:.3g} m) too small for the "
      "speeds. Fix: use simulation.dt = \"auto\" and contact.stiffness = \"auto\", or a smaller dt, a stiffer contact, "
      "a larger subspheres.diameter",
      c.dt, c.limits.stability_limit, c.k_c, c.def.subspheres.diameter);
  if (c.def.subspheres.model == Model::siphpm && c.siphpm.integrator == RestoringIntegrator::explicit_)
    s += "; with subspheres.restoring_integrator = \"explicit\", dt must stay well below the restoring period: use "
         "\"exact\"";
  return s;
}

}  // namespace

void check_state(const World& w, int64_t step, const ResolvedCase& c) {
  const Hosts& h = w.hosts;
  const double v_max = speed_limit(c);
  // Fast pass: one sum and one maximum; a NaN or inf anywhere makes the sum non-finite.
  double sum = 0.0, v2_max = 0.0;
  for (size_t i = 0; i < h.size(); ++i) {
    sum += h.x[i] + h.y[i] + h.angle[i] + h.omega[i] + h.vx[i] + h.vy[i];  // max() would pass a NaN over
    v2_max = std::max(v2_max, h.vx[i] * h.vx[i] + h.vy[i] * h.vy[i]);
  }
  for (size_t m = 0; m < w.subs.size(); ++m) sum += w.subs.x[m] + w.subs.y[m];
  if (std::isfinite(sum) && std::isfinite(v2_max) && v2_max <= v_max * v_max) return;
  for (size_t i = 0; i < h.size(); ++i) {
    if (host_ok(h, i, v_max) && subs_ok(w, i)) continue;
    const double v = std::hypot(h.vx[i], h.vy[i]);
    const std::string what =
        std::isfinite(v) && std::isfinite(h.x[i]) && std::isfinite(h.y[i]) && subs_ok(w, i)
            ? fmt::format("moves at {:.3g} m/s, far above the {:.3g} m/s no grain can reach in this hopper", v, v_max)
            : fmt::format("has a non-finite state (x = {}, y = {}, vx = {}, vy = {}, omega = {})", h.x[i], h.y[i],
                          h.vx[i], h.vy[i], h.omega[i]);
    throw NumericalFailure(fmt::format("host {} {} at t = {:.6f} s (step {}): the integration blew up; {}", h.id[i],
                                       what, w.time, step, causes(c)));
  }
  throw NumericalFailure(fmt::format("the state holds a non-finite value at t = {:.6f} s (step {}): the integration "
                                     "blew up; {}",
                                     w.time, step, causes(c)));
}

}  // namespace sipdem
