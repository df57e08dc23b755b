#include "sipdem/scenario/clogging.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sipdem/measure/bed.hpp"
#include "sipdem/scenario/arch.hpp"
#include "sipdem/scenario/silo_measures.hpp"

namespace sipdem {

namespace {

// The blow: every grain in the silo (centroid above the orifice plane) within D_o of the
// orifice centre receives the
// upward acceleration a_blow for the coming step, as the velocity change a_blow dt of the
// host and of its sub-spheres (a rigid kick): a finite force, which the contacts resist.
void blow(World& w, const ResolvedCase& c) {
  const double reach = c.def.hopper.orifice, dv = c.def.clogging.blow_acceleration * c.dt;
  Hosts& h = w.hosts;
  for (size_t i = 0; i < h.size(); ++i) {
    if (h.y[i] < 0.0 || std::hypot(h.x[i], h.y[i]) >= reach) continue;
    h.vy[i] += dv;
    for (int32_t m = h.sub_begin[i]; m < h.sub_begin[i] + h.sub_count[i]; ++m) w.subs.vy[m] += dv;
  }
}

// The shaking, in the silo's frame: walls displaced by y_w = A (1 - cos w tau) give every
// grain the inertial acceleration -y_w'' = -A w^2 cos w tau on top of gravity.
void shake(World& w, const ResolvedCase& c, double tau) {
  const CloggingDef& p = c.def.clogging;
  const double omega = 2.0 * std::numbers::pi * p.vibrate_frequency;
  w.gravity = {0.0, -c.gravity - p.vibrate_amplitude * omega * omega * std::cos(omega * tau)};
}

void perturb(RunState& st, const ResolvedCase& c, const ClogState& cs) {
  if (c.def.clogging.unclog == Unclog::blow) blow(st.world, c);
  else shake(st.world, c, st.world.time - cs.perturb_start);
}

}  // namespace

bool clog_detected(const World& w, const ResolvedCase& c, double since) {
  const double elapsed = w.time - since;
  if (elapsed > clog_detect_time(c.def)) return true;
  const double eps = c.def.clogging.kinetic_energy_threshold, d = c.props.equivalent_diameter;
  if (eps <= 0.0 || elapsed < std::sqrt(2.0 * d / c.gravity)) return false;
  // KE < eps M g d_eq, with KE = M v_rms^2 / 2
  const BedState bed = bed_state(w.hosts, 0.0);
  return bed.hosts > 0 && bed.rms_speed * bed.rms_speed < 2.0 * eps * c.gravity * d;
}

double vibrate_time(const CloggingDef& p) {
  return std::ceil(p.vibrate_duration * p.vibrate_frequency - 1e-9) / p.vibrate_frequency;
}

std::string drive_clogging(RunState& st, const ResolvedCase& c, ClogState& cs, double last_exit) {
  const CloggingDef& p = c.def.clogging;
  World& w = st.world;
  RunResult& r = st.result;
  const double t = w.time;
  if (cs.perturb_start >= 0.0) {
    if (t < cs.perturb_end) {
      perturb(st, c, cs);
      return "";
    }
    w.gravity = {0.0, -c.gravity};
    cs.perturb_start = -1.0;
  }
  const double end = std::max(last_exit, cs.perturb_end);
  if (!clog_detected(w, c, end)) return "";
  r.clogged = true;
  cs.pending = {};
  const int size = r.discharged - cs.discharged_at_start;
  if (size == 0 && !r.avalanches.empty()) {
    // The perturbation left the arch standing: the same clog goes on, and is perturbed
    // again; its arch is the one standing now.
    r.avalanches.back().clog_duration = t - (r.avalanches.back().end + r.t_open);
    r.avalanches.back().arch = find_arch(w, st.stepper);
  } else {
    r.avalanches.push_back({cs.avalanche_start - r.t_open, end - r.t_open, size, t - end, find_arch(w, st.stepper)});
    if (p.avalanches > 0 && static_cast<int>(r.avalanches.size()) >= p.avalanches) return "avalanches";
  }
  cs.avalanche_start = t;
  cs.discharged_at_start = r.discharged;
  cs.perturb_start = t;
  cs.perturb_end = t + (p.unclog == Unclog::blow ? p.blow_duration : vibrate_time(p));
  perturb(st, c, cs);
  return "";
}

void put_clog_state(ByteWriter& w, const ClogState& cs) {
  w.f64(cs.avalanche_start);
  w.i32(cs.discharged_at_start);
  w.f64(cs.perturb_start);
  w.f64(cs.perturb_end);
  put_outlet(w, cs.pending);
}

ClogState get_clog_state(ByteReader& r) {
  ClogState cs;
  cs.avalanche_start = r.f64();
  cs.discharged_at_start = r.i32();
  cs.perturb_start = r.f64();
  cs.perturb_end = r.f64();
  cs.pending = get_outlet(r);
  return cs;
}

}  // namespace sipdem
