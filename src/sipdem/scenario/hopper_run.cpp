#include "sipdem/scenario/hopper_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "sipdem/measure/fields.hpp"
#include "sipdem/measure/mixing.hpp"
#include "sipdem/scenario/hopper_geometry.hpp"
#include "sipdem/scenario/pour.hpp"
#include "sipdem/scenario/silo_measures.hpp"

namespace sipdem {

namespace {

// The fixed quantities of a run derived from the case.
struct HopperFrame {
  HopperGeometry geometry;
  double y_exit;  // exit line, m
  double v_rest;  // rest criterion, m/s

  explicit HopperFrame(const ResolvedCase& c)
      : geometry(c.def.hopper, c.def.obstacle),
        y_exit(-exit_depth_diameters * c.largest_equivalent_diameter),
        v_rest(rest_speed_fraction * std::sqrt(c.gravity * c.largest_equivalent_diameter)) {}
};

// Initial height layers for colouring: ten bands of equal height over the settled bed.
void assign_layers(Hosts& h, double surface) {
  for (size_t i = 0; i < h.size(); ++i)
    h.layer[i] = std::clamp(static_cast<int32_t>(10.0 * h.y[i] / surface), 0, 9);
}

void set_up(RunState& st, const ResolvedCase& c) {
  const HopperCase& d = c.def;
  const HopperFrame f(c);
  World& w = st.world;
  w.gravity = {0.0, -c.gravity};
  w.shapes = c.shapes;
  w.walls = f.geometry.walls(d.contact.wall_friction);
  size_t k = 0;
  for (const PourSite& site : pour_sites(f.geometry, c.largest_reach, d.simulation.seed, d.particles.count))
    add_host(w, c.charge[k++], site.position, site.angle, 0);

  Stepper& s = st.stepper;
  s = case_stepper(c);
  s.drag = c.heaviest_mass * c.gravity / fill_terminal_speed;
  const double margin = 4.0 * c.largest_reach;
  s.neighbor.lo = {-0.5 * f.geometry.width - margin, f.y_exit - margin};
  s.neighbor.hi = {0.5 * f.geometry.width + margin, f.geometry.height + margin};
  st.scene = HopperScene{};
}

void at_series(RunState& st, const ResolvedCase& c, const BedState& bed, const SeriesRow& row,
               const RunCallbacks& cb) {
  const HopperFrame f(c);
  HopperScene& sc = std::any_cast<HopperScene&>(st.scene);
  World& w = st.world;
  RunResult& r = st.result;
  const double in_phase = w.time - sc.phase_start;
  if (st.phase == Phase::fill &&
      ((in_phase >= fill_min_time && bed.rms_speed < f.v_rest) || in_phase >= fill_max_time)) {
    if (in_phase >= fill_max_time && cb.note)
      cb.note(fmt::format("filling: bed not at rest after {} s (rms speed {:.3g} m/s); continuing", fill_max_time,
                          bed.rms_speed));
    st.phase = Phase::settle;
    sc.phase_start = w.time;
    st.stepper.drag = 0.0;
  } else if (st.phase == Phase::settle &&
             ((in_phase >= settle_min_time && bed.rms_speed < f.v_rest) || in_phase >= settle_max_time)) {
    if (in_phase >= settle_max_time && cb.note)
      cb.note(fmt::format("settling: bed not at rest after {} s (rms speed {:.3g} m/s); opening anyway",
                          settle_max_time, bed.rms_speed));
    st.phase = Phase::discharge;
    sc.phase_start = w.time;
    r.t_open = w.time;
    r.settle_rms_speed = bed.rms_speed;
    r.voidage_at_opening = row.voidage;
    sc.last_exit = w.time;
    sc.clog.avalanche_start = w.time;
    assign_layers(w.hosts, bed.surface);
    for (size_t i = 0; i < w.hosts.size(); ++i)
      sc.refill_level = std::max(sc.refill_level, w.hosts.y[i] + w.hosts.reach[i]);
    w.walls[HopperGeometry::plug_wall].active = false;
    rebuild_neighbors(w, st.stepper);
    if (cb.note)
      cb.note(fmt::format("opened the orifice at t = {:.3f} s: bed at rest (rms speed {:.2g} m/s), surface "
                          "{:.3f} m, voidage {:.3f}",
                          w.time, bed.rms_speed, bed.surface, row.voidage));
  }
}

// A host whose centroid is below the exit line has left: its exit is recorded once. Then
// the step's sample of the outlet profile (silo_measures.hpp).
void after_step(RunState& st, const ResolvedCase& c, const RunCallbacks& cb) {
  if (st.phase != Phase::discharge) return;
  const double y_exit = HopperFrame(c).y_exit;
  HopperScene& sc = std::any_cast<HopperScene&>(st.scene);
  const World& w = st.world;
  RunResult& r = st.result;
  st.counted.resize(w.hosts.size(), 0);
  bool exited = false;
  for (size_t i = 0; i < w.hosts.size(); ++i) {
    if (st.counted[i] || w.hosts.y[i] >= y_exit) continue;
    st.counted[i] = 1;
    exited = true;
    ++r.discharged;
    sc.last_exit = w.time;
    r.exit_times.push_back(w.time - r.t_open);
    r.exit_species.push_back(w.shapes[static_cast<size_t>(w.hosts.shape[i])].species);
    r.discharged_mass += w.hosts.mass[i];
    if (c.def.hopper.refill) sc.refill_shapes.push_back(w.hosts.shape[i]);
    if (st.pending_since < 0) st.pending_since = r.steps;
    if (!cb.exit) continue;
    ExitEvent e{w.time - r.t_open, r.discharged, c.shapes.size() > 1 ? r.discharged_mass : r.discharged * c.mass,
                static_cast<double>(r.discharged) / r.inserted, {}};
    if (is_mixture(c.def)) e.species_discharged = species_counts(r.exit_species, c.species.size());
    cb.exit(e);
  }
  sample_outlet_window(st, c, sc.clog, exited);
}

// The height a grain of bounding radius `reach` centred at x must clear: the top of every
// host (settled or falling), of the obstacle whose bounding disc it would touch, and of the
// floor or inclined wall below it.
double column_top(const World& w, const ResolvedCase& c, const HopperGeometry& g, double x, double reach) {
  double top = std::max(0.0, g.lowest_clear_centre(x, reach) - reach);
  for (size_t i = 0; i < w.hosts.size(); ++i)
    if (std::abs(w.hosts.x[i] - x) < w.hosts.reach[i] + reach) top = std::max(top, w.hosts.y[i] + w.hosts.reach[i]);
  if (c.def.obstacle.shape != ObstacleShape::none) {
    const Wall& ob = w.walls[HopperGeometry::obstacle_wall];
    if (x + reach > std::min(ob.a.x, ob.b.x) - ob.radius && x - reach < std::max(ob.a.x, ob.b.x) + ob.radius)
      top = std::max(top, std::max(ob.a.y, ob.b.y) + ob.radius);
  }
  return top;
}

// Refill: each exited particle (all dropped by now) comes back as itself (its shape, so its
// species and size) at rest with a random orientation, just above the bed, by its own
// reach, in the lowest of a few random columns across the bin,
// so it lands about as gently as the pour. A column whose top is at or above the bed's top
// at opening is full; when every column tried is full the particle waits for the next
// regroup, so the bed keeps its height and no rain piles up above it. Each try draws from
// a SplitMix64 stream of the seed, the reinsertion's index and the step, so the refill is
// the same for any thread count.
void at_regroup(RunState& st, const ResolvedCase& c) {
  if (!c.def.hopper.refill) return;
  const HopperGeometry g(c.def.hopper, c.def.obstacle);
  HopperScene& sc = std::any_cast<HopperScene&>(st.scene);
  World& w = st.world;
  RunResult& r = st.result;
  constexpr int columns_tried = 8;
  while (!sc.refill_shapes.empty()) {  // the exits not yet put back, r.discharged - r.reinserted
    const int32_t shape = sc.refill_shapes.front();
    const double reach = w.shapes[static_cast<size_t>(shape)].decoration.max_reach;
    const double half = 0.5 * g.width - 1.05 * reach;  // clear of the side walls
    SplitMix64 rng{SplitMix64{c.def.simulation.seed ^ refill_stream}.next() + static_cast<uint64_t>(r.reinserted)};
    rng = SplitMix64{rng.next() + static_cast<uint64_t>(r.steps)};
    double x = 0.0, top = sc.refill_level;
    for (int k = 0; k < columns_tried; ++k) {
      const double xk = (2.0 * rng.uniform() - 1.0) * half;
      const double tk = column_top(w, c, g, xk, reach);
      if (tk < top) x = xk, top = tk;
    }
    if (top >= sc.refill_level) return;  // the bed is full where it was tried
    const double angle = 2.0 * std::numbers::pi * rng.uniform();
    add_host(w, shape, {x, top + 1.05 * reach}, angle, 9);  // the top layer
    w.hosts.id.back() = r.inserted + r.reinserted;          // a new identity, after all others
    sc.refill_shapes.erase(sc.refill_shapes.begin());
    ++r.reinserted;
  }
}

// Without a perturbation the first clog ends the run; with one, the clogging protocol
// (clogging.hpp) breaks each clog and counts the avalanches.
std::string stop_reason(RunState& st, const ResolvedCase& c) {
  const HopperCase& d = c.def;
  HopperScene& sc = std::any_cast<HopperScene&>(st.scene);
  RunResult& r = st.result;
  const double t = st.world.time;
  if (st.phase == Phase::discharge && !d.hopper.refill && r.inserted - r.discharged == 0) return "empty";
  if (st.phase == Phase::discharge && d.clogging.unclog == Unclog::none && clog_detected(st.world, c, sc.last_exit)) {
    r.clogged = true;
    return "clogged";
  }
  if (st.phase == Phase::discharge && d.clogging.unclog != Unclog::none)
    if (std::string why = drive_clogging(st, c, sc.clog, sc.last_exit); !why.empty()) return why;
  if (t >= d.simulation.end_time) return "end_time";
  return "";
}

// The stop reason, and at the stop the residual heap (silo_measures.hpp).
std::string stop_rule(RunState& st, const ResolvedCase& c) {
  std::string why = stop_reason(st, c);
  if (!why.empty()) measure_residual_heap(st, c);
  return why;
}

// The voidage below the free surface and in the box above the orifice, on the nominal
// and the envelope basis.
void series_fields(const RunState& st, const ResolvedCase& c, const BedState& bed, SeriesRow& row) {
  const HopperGeometry g(c.def.hopper);
  const double area = g.interior_area_below(bed.surface);
  const bool one_shape = c.shapes.size() == 1;
  const double solid = one_shape ? bed.hosts * c.def.particles.area : bed_area(st.world, 0.0, AreaBasis::nominal);
  row.voidage = area > 0.0 ? 1.0 - solid / area : 1.0;
  row.orifice_voidage = orifice_voidage(st.world, c.def.hopper.orifice);
  const double envelope = one_shape ? bed.hosts * c.cover.envelope_area : bed_area(st.world, 0.0, AreaBasis::envelope);
  row.envelope_voidage = area > 0.0 ? 1.0 - envelope / area : 1.0;
  if (is_mixture(c.def)) row.mixing_index = lacey_index(st.world, mixing_cell_diameters * c.largest_equivalent_diameter);
  row.envelope_orifice_voidage = orifice_voidage(st.world, c.def.hopper.orifice, AreaBasis::envelope);
}

void put_scene(ByteWriter& w, const RunState& st) {
  const HopperScene& sc = std::any_cast<const HopperScene&>(st.scene);
  w.f64(sc.phase_start);
  w.f64(sc.last_exit);
  w.f64(sc.refill_level);
  w.i32s(sc.refill_shapes);
  put_clog_state(w, sc.clog);
}

void get_scene(ByteReader& r, RunState& st) {
  HopperScene sc;
  sc.phase_start = r.f64();
  sc.last_exit = r.f64();
  sc.refill_level = r.f64();
  sc.refill_shapes = r.i32s();
  const size_t waiting = sc.refill_shapes.size();  // none without refill, else every exit not put back
  if ((waiting != 0 && waiting != static_cast<size_t>(st.result.discharged - st.result.reinserted)) ||
      std::any_of(sc.refill_shapes.begin(), sc.refill_shapes.end(),
                  [&](int32_t k) { return k < 0 || static_cast<size_t>(k) >= st.world.shapes.size(); }))
    throw DecodeError("the particles waiting for refill do not match the exits or the shapes");
  sc.clog = get_clog_state(r);
  st.scene = sc;
}

}  // namespace

const Scenario hopper_scenario{"hopper", set_up, at_series, after_step, at_regroup, stop_rule, series_fields, put_scene, get_scene};

}  // namespace sipdem
