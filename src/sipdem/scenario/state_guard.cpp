#include "sipdem/scenario/state_guard.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "sipdem/scenario/run.hpp"

namespace sipdem {

namespace {

double speed_limit(const ResolvedCase& c) { return blowup_speed_factor * std::sqrt(2.0 * c.gravity * c.def.hopper.height); }

bool host_ok(const Hosts& h, size_t i, double v_max) {
  const double v2 = h.vx[i] * h.vx[i] + h.vy[i] * h.vy[i];
  return std::isfinite(h.x[i]) && std::isfinite(h.y[i]) && std::isfinite(h.angle[i]) && std::isfinite(h.omega[i]) &&
         std::isfinite(v2) && v2 <= v_max * v_max;
}

// A sub-sphere's own state (siphpm; its position follows from the host, the host's free
// response and its own offset y): finite, and its offset y no larger than its own
// diameter (the free response is far smaller). Beyond that there is no pseudo-rigid
// skin left, and the restoring spring's integration has failed. One sum (a NaN or inf
// anywhere makes it non-finite) and one maximum, sub-sphere after sub-sphere.
struct SubSphereCheck {
  double sum = 0.0, excess = 0.0;
  void add(const SubSpheres& b, size_t m) {
    const FreeSubSphereState& o = b.free_sub_state[m];
    const Vec2 q = b.placement_offset[m];
    sum += o.dzeta.x + o.dzeta.y + o.dzeta_rate.x + o.dzeta_rate.y + q.x + q.y;
    excess = std::max(excess, dot(o.dzeta, o.dzeta) - 4.0 * b.radius[m] * b.radius[m]);
  }
  bool ok() const { return std::isfinite(sum) && excess <= 0.0; }
};

bool subs_ok(const SubSpheres& b, size_t m0, size_t m1) {
  if (!b.free_state) return true;
  SubSphereCheck c;
  for (size_t m = m0; m < m1; ++m) c.add(b, m);
  return c.ok();
}

// The fast pass reads only the perturbed sub-spheres: the others hold no offset, force or
// placement of their own (y = 0, placed at s; a checkpoint read checks it), so they can
// go wrong only with their host's free response, which is checked on its own.
bool perturbed_ok(const World& w, const PerturbedSubSpheres& st) {
  if (!w.subs.free_state || st.count.empty()) return true;
  SubSphereCheck c;
  for (size_t i = 0; i < w.hosts.size(); ++i) {
    const int32_t* list = st.sub.data() + w.hosts.sub_begin[i];
    for (int32_t k = 0; k < st.count[i]; ++k) c.add(w.subs, static_cast<size_t>(list[k]));
  }
  return c.ok();
}

// A host's free response (siphpm): finite.
bool free_response_ok(const FreeResponse& r) {
  double sum = 0.0;
  for (const Vec2* v : response_maps(r)) sum += v->x + v->y;
  return std::isfinite(sum);
}

bool subs_ok(const World& w, size_t i) {
  const Hosts& h = w.hosts;
  const size_t m0 = static_cast<size_t>(h.sub_begin[i]), m1 = m0 + static_cast<size_t>(h.sub_count[i]);
  return (h.free_response.empty() || free_response_ok(h.free_response[i])) && subs_ok(w.subs, m0, m1);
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

void check_state(const World& w, const PerturbedSubSpheres& perturbed, int64_t step, const ResolvedCase& c) {
  const Hosts& h = w.hosts;
  const double v_max = speed_limit(c);
  // Fast pass: one sum and one maximum; a NaN or inf anywhere makes the sum non-finite.
  double sum = 0.0, v2_max = 0.0;
  for (size_t i = 0; i < h.size(); ++i) {
    sum += h.x[i] + h.y[i] + h.angle[i] + h.omega[i] + h.vx[i] + h.vy[i];  // max() would pass a NaN over
    v2_max = std::max(v2_max, h.vx[i] * h.vx[i] + h.vy[i] * h.vy[i]);
  }
  if (std::isfinite(sum) && std::isfinite(v2_max) && v2_max <= v_max * v_max &&
      std::all_of(h.free_response.begin(), h.free_response.end(), free_response_ok) && perturbed_ok(w, perturbed))
    return;
  for (size_t i = 0; i < h.size(); ++i) {
    if (host_ok(h, i, v_max) && subs_ok(w, i)) continue;
    const double v = std::hypot(h.vx[i], h.vy[i]);
    std::string what;
    if (!std::isfinite(v) || !std::isfinite(h.x[i]) || !std::isfinite(h.y[i]))
      what = fmt::format("has a non-finite state (x = {}, y = {}, vx = {}, vy = {}, omega = {})", h.x[i], h.y[i],
                         h.vx[i], h.vy[i], h.omega[i]);
    else if (!subs_ok(w, i))
      what = "has a sub-sphere farther from its anchor on the border than its own diameter, or not finite: the "
             "restoring spring no longer holds it";
    else
      what = fmt::format("moves at {:.3g} m/s, far above the {:.3g} m/s no grain can reach in this hopper", v, v_max);
    throw NumericalFailure(fmt::format("host {} {} at t = {:.6f} s (step {}): the integration blew up; {}", h.id[i],
                                       what, w.time, step, causes(c)));
  }
  throw NumericalFailure(fmt::format("the state holds a non-finite value at t = {:.6f} s (step {}): the integration "
                                     "blew up; {}",
                                     w.time, step, causes(c)));
}

}  // namespace sipdem
