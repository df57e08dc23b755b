#include "sipdem/scenario/hopper_run.hpp"

#include <cmath>

#include <fmt/format.h>

#include "sipdem/integrate/stepper.hpp"
#include "sipdem/measure/bed.hpp"
#include "sipdem/physics/contact_forces.hpp"
#include "sipdem/scenario/hopper_geometry.hpp"
#include "sipdem/scenario/pour.hpp"

namespace sipdem {

std::string to_string(Phase p) {
  switch (p) {
    case Phase::fill: return "fill";
    case Phase::settle: return "settle";
    case Phase::discharge: return "discharge";
  }
  return "?";
}

namespace {

// Removes the hosts that left below the exit line and renumbers the neighbour list.
void remove_exited(World& w, Stepper& s, double y_exit) {
  std::vector<char> gone(w.hosts.size());
  for (size_t i = 0; i < gone.size(); ++i) gone[i] = w.hosts.y[i] < y_exit;
  std::vector<int32_t> sub_map;
  remove_hosts(w, gone, sub_map);
  rebuild_neighbors(w, s, &sub_map);
}

// Initial height layers for colouring: ten bands of equal height over the settled bed.
void assign_layers(Hosts& h, double surface) {
  for (size_t i = 0; i < h.size(); ++i)
    h.layer[i] = std::clamp(static_cast<int32_t>(10.0 * h.y[i] / surface), 0, 9);
}

}  // namespace

HopperResult run_hopper(const ResolvedCase& c, const HopperCallbacks& cb) {
  const HopperCase& d = c.def;
  const HopperGeometry g(d.hopper);
  const double d_eq = c.props.equivalent_diameter;
  const double y_exit = -exit_depth_diameters * d_eq;
  const double v_rest = rest_speed_fraction * std::sqrt(9.81 * d_eq);
  const double d_s = d.subspheres.diameter;

  World w;
  w.shapes.push_back({c.shape, c.decoration, c.mass, c.inertia});
  w.walls = g.walls(d.contact.wall_friction);
  for (const PourSite& site : pour_sites(g, c.decoration.max_reach, d.simulation.seed, d.particles.count))
    add_host(w, 0, site.position, site.angle, 0);

  Stepper s;
  s.model = d.subspheres.model;
  s.dt = c.dt;
  s.contact = {c.k_c, c.k_c, c.zeta, c.zeta_wall, d.contact.friction};
  s.siphpm = c.siphpm;
  s.drag = c.mass * 9.81 / fill_terminal_speed;
  double r_min = c.decoration.subspheres.front().radius;
  s.neighbor.skin = 2.0 * r_min;  // one sub-sphere diameter: fewest rebuilds for the pairs it adds
  const double margin = 4.0 * c.decoration.max_reach;
  s.neighbor.lo = {-0.5 * g.width - margin, y_exit - margin};
  s.neighbor.hi = {0.5 * g.width + margin, g.height + margin};
  prepare(w, s);

  HopperResult r;
  r.inserted = static_cast<int>(w.hosts.size());
  Phase phase = Phase::fill;
  double phase_start = 0.0;
  double next_series = 0.0;
  double last_exit = 0.0;
  int in_bed_at_open = 0;
  int64_t pending_since = -1;  // step at which the oldest not yet removed exit happened
  std::vector<char> counted;   // per host: its exit was already recorded

  auto emit_series = [&](const BedState& bed) {
    const ContactStats st = contact_stats(w, s.list);
    const double area = g.interior_area_below(bed.surface);
    const SkinDeviation dz = skin_deviation(w.subs);
    SeriesRow row{w.time, phase, bed.kinetic_energy, st.contacts, st.wall_contacts, st.max_overlap / d_s,
                  area > 0.0 ? 1.0 - bed.hosts * d.particles.area / area : 1.0,
                  r.inserted - r.discharged, r.discharged, dz.max / d_s, dz.mean / d_s};
    r.max_overlap_ds = std::max(r.max_overlap_ds, row.max_overlap_ds);
    r.max_dzeta_ds = std::max(r.max_dzeta_ds, row.max_dzeta_ds);
    if (!std::isfinite(bed.kinetic_energy))
      throw NumericalFailure(fmt::format("non-finite kinetic energy at t = {:.6f} s (step {}): the integration "
                                         "blew up; use dt = \"auto\" or a smaller dt",
                                         w.time, r.steps));
    if (row.max_overlap_ds > overlap_guard_fraction)
      throw NumericalFailure(fmt::format(
          "overlap of {:.2f} d_s at t = {:.6f} s (step {}), beyond the bound {} d_s: dt too large or stiffness too "
          "low; use dt = \"auto\" and stiffness = \"auto\"",
          row.max_overlap_ds, w.time, r.steps, overlap_guard_fraction));
    if (cb.series) cb.series(row);
    return row;
  };

  while (true) {
    if (w.time >= next_series - 1e-12) {
      next_series += d.output.series_interval;
      const BedState bed = bed_state(w.hosts, 0.0);
      const SeriesRow row = emit_series(bed);
      const double in_phase = w.time - phase_start;
      if (phase == Phase::fill && ((in_phase >= fill_min_time && bed.rms_speed < v_rest) || in_phase >= fill_max_time)) {
        if (in_phase >= fill_max_time && cb.note)
          cb.note(fmt::format("filling: bed not at rest after {} s (rms speed {:.3g} m/s); continuing", fill_max_time,
                              bed.rms_speed));
        phase = Phase::settle;
        phase_start = w.time;
        s.drag = 0.0;
      } else if (phase == Phase::settle &&
                 ((in_phase >= settle_min_time && bed.rms_speed < v_rest) || in_phase >= settle_max_time)) {
        if (in_phase >= settle_max_time && cb.note)
          cb.note(fmt::format("settling: bed not at rest after {} s (rms speed {:.3g} m/s); opening anyway",
                              settle_max_time, bed.rms_speed));
        phase = Phase::discharge;
        phase_start = w.time;
        r.t_open = w.time;
        r.settle_rms_speed = bed.rms_speed;
        r.voidage_at_opening = row.voidage;
        last_exit = w.time;
        in_bed_at_open = r.inserted;
        assign_layers(w.hosts, bed.surface);
        w.walls[HopperGeometry::plug_wall].active = false;
        rebuild_neighbors(w, s);
        if (cb.note)
          cb.note(fmt::format("opened the orifice at t = {:.3f} s: bed at rest (rms speed {:.2g} m/s), surface "
                              "{:.3f} m, voidage {:.3f}",
                              w.time, bed.rms_speed, bed.surface, row.voidage));
      }
    }
    const int in_bed = r.inserted - r.discharged;
    if (phase == Phase::discharge && in_bed == 0) { r.stop_reason = "empty"; break; }
    if (phase == Phase::discharge && w.time - last_exit > d.hopper.clog_time) {
      r.stop_reason = "clogged";
      r.clogged = true;
      break;
    }
    if (w.time >= d.simulation.end_time) { r.stop_reason = "end_time"; break; }

    step(w, s);
    ++r.steps;
    r.subsphere_steps += static_cast<int64_t>(w.subs.size());

    if (phase == Phase::discharge) {
      counted.resize(w.hosts.size(), 0);
      for (size_t i = 0; i < w.hosts.size(); ++i) {
        if (counted[i] || w.hosts.y[i] >= y_exit) continue;
        counted[i] = 1;
        ++r.discharged;
        last_exit = w.time;
        r.exit_times.push_back(w.time - r.t_open);
        if (pending_since < 0) pending_since = r.steps;
        if (cb.exit)
          cb.exit({w.time - r.t_open, r.discharged, r.discharged * c.mass,
                   static_cast<double>(r.discharged) / in_bed_at_open});
      }
      // Exited hosts keep falling freely below the exit line; remove them in batches.
      if (pending_since >= 0 && r.steps - pending_since >= 50) {
        remove_exited(w, s, y_exit);
        counted.assign(w.hosts.size(), 0);
        pending_since = -1;
      }
    }
    if (cb.progress && r.steps % 256 == 0)
      cb.progress({phase, w.time, r.t_open, r.inserted - r.discharged, r.discharged, r.inserted, r.steps});
  }
  const BedState bed = bed_state(w.hosts, 0.0);
  emit_series(bed);
  r.in_bed = r.inserted - r.discharged;
  r.t_end = w.time;
  r.neighbor_builds = s.list.builds;
  return r;
}

}  // namespace sipdem
