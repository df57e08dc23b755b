#include "sipdem/scenario/hopper_run.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "sipdem/integrate/stepper.hpp"
#include "sipdem/measure/bed.hpp"
#include "sipdem/measure/fields.hpp"
#include "sipdem/measure/fingerprint.hpp"
#include "sipdem/neighbor/spatial_order.hpp"
#include "sipdem/physics/contact_forces.hpp"
#include "sipdem/scenario/hopper_geometry.hpp"
#include "sipdem/scenario/pour.hpp"
#include "sipdem/scenario/state_guard.hpp"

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

// Drops the hosts whose exit is recorded (`counted`), puts the others in spatial order
// (neighbor/spatial_order.hpp) and renumbers the neighbour list: one pass over the
// arrays and one build for both jobs.
void regroup(World& w, Stepper& s, std::vector<char>& counted) {
  counted.resize(w.hosts.size(), 0);
  // The spare list only lends its storage to the next build; let it go before the
  // arrays are copied, so the copies and the build's fresh storage never coexist with
  // it (what a sub-sphere costs at the peak stays that of a plain build).
  s.spare = NeighborList{};
  const double cell = 2.0 * *std::max_element(w.hosts.reach.begin(), w.hosts.reach.end());
  std::vector<int32_t> sub_map;
  reorder_hosts(w, spatial_order(w.hosts, s.neighbor, cell, counted), sub_map);
  rebuild_neighbors(w, s, &sub_map);
  counted.assign(w.hosts.size(), 0);
}

// Initial height layers for colouring: ten bands of equal height over the settled bed.
void assign_layers(Hosts& h, double surface) {
  for (size_t i = 0; i < h.size(); ++i)
    h.layer[i] = std::clamp(static_cast<int32_t>(10.0 * h.y[i] / surface), 0, 9);
}

}  // namespace

namespace {

// The fixed quantities of a run derived from the case.
struct HopperFrame {
  HopperGeometry geometry;
  double y_exit;  // exit line, m
  double v_rest;  // rest criterion, m/s
  double d_s;

  explicit HopperFrame(const ResolvedCase& c)
      : geometry(c.def.hopper),
        y_exit(-exit_depth_diameters * c.props.equivalent_diameter),
        v_rest(rest_speed_fraction * std::sqrt(c.gravity * c.props.equivalent_diameter)),
        d_s(c.def.subspheres.diameter) {}
};

}  // namespace

HopperState start_hopper(const ResolvedCase& c) {
  const HopperCase& d = c.def;
  const HopperFrame f(c);
  HopperState st;
  World& w = st.world;
  w.gravity = {0.0, -c.gravity};
  w.shapes.push_back({c.shape, c.decoration, c.mass, c.inertia, c.spheropolygon});
  w.walls = f.geometry.walls(d.contact.wall_friction);
  for (const PourSite& site : pour_sites(f.geometry, c.decoration.max_reach, d.simulation.seed, d.particles.count))
    add_host(w, 0, site.position, site.angle, 0);

  Stepper& s = st.stepper;
  s = case_stepper(c);
  s.drag = c.mass * c.gravity / fill_terminal_speed;
  const double margin = 4.0 * c.decoration.max_reach;
  s.neighbor.lo = {-0.5 * f.geometry.width - margin, f.y_exit - margin};
  s.neighbor.hi = {0.5 * f.geometry.width + margin, f.geometry.height + margin};
  prepare(w, s);
  st.result.inserted = static_cast<int>(w.hosts.size());
  return st;
}

void advance_hopper(HopperState& st, const ResolvedCase& c, const HopperCallbacks& cb, int64_t max_steps) {
  const HopperCase& d = c.def;
  const HopperFrame f(c);
  const HopperGeometry& g = f.geometry;
  World& w = st.world;
  Stepper& s = st.stepper;
  HopperResult& r = st.result;

  auto emit_series = [&](const BedState& bed) {
    const ContactStats& cs = s.contacts;
    const double area = g.interior_area_below(bed.surface);
    const SkinDeviation dz = skin_deviation(w);
    SeriesRow row{w.time, st.phase, bed.kinetic_energy, cs.contacts, cs.wall_contacts, cs.max_overlap / f.d_s,
                  area > 0.0 ? 1.0 - bed.hosts * d.particles.area / area : 1.0,
                  r.inserted - r.discharged, r.discharged, dz.max / f.d_s, dz.mean / f.d_s};
    row.orifice_voidage = orifice_voidage(w, d.hopper.orifice);
    row.envelope_voidage = area > 0.0 ? 1.0 - bed.hosts * c.cover.envelope_area / area : 1.0;
    row.envelope_orifice_voidage = orifice_voidage(w, d.hopper.orifice, AreaBasis::envelope);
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

  const int64_t stop_at = max_steps < 0 ? INT64_MAX : r.steps + max_steps;
  while (!st.done && r.steps < stop_at) {
    if (d.output.frame_interval > 0.0 && w.time >= st.next_frame - 1e-12) {
      st.next_frame += d.output.frame_interval;
      sync_subspheres(w, s);
      if (cb.frame) cb.frame(w, {st.next_frame_index, w.time, st.phase, r.t_open, r.discharged, r.inserted});
      ++st.next_frame_index;
    }
    if (w.time >= st.next_series - 1e-12) {
      st.next_series += d.output.series_interval;
      const BedState bed = bed_state(w.hosts, 0.0);
      const SeriesRow row = emit_series(bed);
      const double in_phase = w.time - st.phase_start;
      if (st.phase == Phase::fill &&
          ((in_phase >= fill_min_time && bed.rms_speed < f.v_rest) || in_phase >= fill_max_time)) {
        if (in_phase >= fill_max_time && cb.note)
          cb.note(fmt::format("filling: bed not at rest after {} s (rms speed {:.3g} m/s); continuing", fill_max_time,
                              bed.rms_speed));
        st.phase = Phase::settle;
        st.phase_start = w.time;
        s.drag = 0.0;
      } else if (st.phase == Phase::settle &&
                 ((in_phase >= settle_min_time && bed.rms_speed < f.v_rest) || in_phase >= settle_max_time)) {
        if (in_phase >= settle_max_time && cb.note)
          cb.note(fmt::format("settling: bed not at rest after {} s (rms speed {:.3g} m/s); opening anyway",
                              settle_max_time, bed.rms_speed));
        st.phase = Phase::discharge;
        st.phase_start = w.time;
        r.t_open = w.time;
        r.settle_rms_speed = bed.rms_speed;
        r.voidage_at_opening = row.voidage;
        st.last_exit = w.time;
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
    if (st.phase == Phase::discharge && in_bed == 0) {
      r.stop_reason = "empty";
    } else if (st.phase == Phase::discharge && w.time - st.last_exit > d.hopper.clog_time) {
      r.stop_reason = "clogged";
      r.clogged = true;
    } else if (w.time >= d.simulation.end_time) {
      r.stop_reason = "end_time";
    }
    if (!r.stop_reason.empty()) {
      emit_series(bed_state(w.hosts, 0.0));
      r.in_bed = r.inserted - r.discharged;
      r.t_end = w.time;
      r.neighbor_builds = s.list.builds;
      sync_subspheres(w, s);
      r.fingerprint = run_fingerprint(w, r.exit_times);
      st.done = true;
      break;
    }

    step(w, s);
    ++r.steps;
    r.subsphere_steps += static_cast<int64_t>(w.subs.size());
    // Before the exit count: a NaN centroid would otherwise count as an exit.
    if (r.steps % guard_interval == 0) check_state(w, s.free.stepped, r.steps, c);

    if (st.phase == Phase::discharge) {
      st.counted.resize(w.hosts.size(), 0);
      for (size_t i = 0; i < w.hosts.size(); ++i) {
        if (st.counted[i] || w.hosts.y[i] >= f.y_exit) continue;
        st.counted[i] = 1;
        ++r.discharged;
        st.last_exit = w.time;
        r.exit_times.push_back(w.time - r.t_open);
        if (st.pending_since < 0) st.pending_since = r.steps;
        if (cb.exit)
          cb.exit({w.time - r.t_open, r.discharged, r.discharged * c.mass,
                   static_cast<double>(r.discharged) / r.inserted});
      }
    }
    // Exited hosts keep falling freely below the exit line, out of reach of the bed, and
    // the bed's order in memory decays as it flows. Removing the one and re-sorting the
    // other renumber the sub-spheres, and so cost a neighbour-list build: do both at once
    // (regroup), when the list is most of the way to a rebuild of its own anyway, so they
    // cost almost no extra builds. Re-sort every sort_interval_builds builds (the count
    // of builds is part of the state, so a resumed run re-sorts at the same steps).
    const bool exits_pending = st.pending_since >= 0;
    const bool sort_due = s.list.builds % sort_interval_builds == sort_interval_builds - 1;
    if ((exits_pending || sort_due) && w.hosts.size() > 0 && s.staleness > regroup_staleness) {
      regroup(w, s, st.counted);
      st.pending_since = -1;
    }
    if (cb.progress && r.steps % 256 == 0)
      cb.progress({st.phase, w.time, r.t_open, r.inserted - r.discharged, r.discharged, r.inserted, r.steps});
  }
  // The caller may read or checkpoint this state: make sure it is whole and a good one.
  sync_subspheres(w, s);
  if (!st.done) check_state(w, s.free.stepped, r.steps, c);
}

HopperResult run_hopper(const ResolvedCase& c, const HopperCallbacks& cb) {
  HopperState st = start_hopper(c);
  advance_hopper(st, c, cb);
  return st.result;
}

}  // namespace sipdem
