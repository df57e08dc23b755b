#include "sipdem/scenario/run.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "sipdem/integrate/stepper.hpp"
#include "sipdem/measure/fields.hpp"
#include "sipdem/measure/fingerprint.hpp"
#include "sipdem/neighbor/spatial_order.hpp"
#include "sipdem/physics/contact_forces.hpp"
#include "sipdem/scenario/scenarios.hpp"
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
// (neighbor/spatial_order.hpp), lets the scenario add hosts and renumbers the neighbour
// list: one pass over the arrays and one build for all three jobs.
void regroup(RunState& st, const ResolvedCase& c) {
  World& w = st.world;
  Stepper& s = st.stepper;
  std::vector<char>& counted = st.counted;
  counted.resize(w.hosts.size(), 0);
  // The spare list only lends its storage to the next build; let it go before the
  // arrays are copied, so the copies and the build's fresh storage never coexist with
  // it (what a sub-sphere costs at the peak stays that of a plain build).
  s.spare = NeighborList{};
  const double cell = 2.0 * *std::max_element(w.hosts.reach.begin(), w.hosts.reach.end());
  std::vector<int32_t> sub_map;
  reorder_hosts(w, spatial_order(w.hosts, s.neighbor, cell, counted), sub_map);
  st.scenario->at_regroup(st, c);
  rebuild_neighbors(w, s, &sub_map);
  counted.assign(w.hosts.size(), 0);
}

// A series row: the shared fields, the scenario's, and the guard on both.
SeriesRow emit_series(RunState& st, const ResolvedCase& c, const BedState& bed, const RunCallbacks& cb) {
  const World& w = st.world;
  RunResult& r = st.result;
  const double d_s = c.def.subspheres.diameter;
  const ContactStats& cs = st.stepper.contacts;
  const SkinDeviation dz = skin_deviation(w);
  // in the bed: the hosts in the world whose exit is not recorded
  const auto pending = std::count(st.counted.begin(), st.counted.end(), char{1});
  SeriesRow row{w.time, st.phase, bed.kinetic_energy, cs.contacts, cs.wall_contacts, cs.max_overlap / d_s, 1.0,
                static_cast<int>(w.hosts.size() - static_cast<size_t>(pending)), r.discharged, dz.max / d_s,
                dz.mean / d_s};
  row.reinserted = r.reinserted;
  st.scenario->series_fields(st, c, bed, row);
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
}

}  // namespace

RunState start_run(const ResolvedCase& c) {
  RunState st;
  st.scenario = &case_scenario(c);
  st.scenario->set_up(st, c);
  prepare(st.world, st.stepper);
  st.result.inserted = static_cast<int>(st.world.hosts.size());
  return st;
}

void advance_run(RunState& st, const ResolvedCase& c, const RunCallbacks& cb, int64_t max_steps) {
  const HopperCase& d = c.def;
  const Scenario& sc = *st.scenario;
  World& w = st.world;
  Stepper& s = st.stepper;
  RunResult& r = st.result;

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
      const SeriesRow row = emit_series(st, c, bed, cb);
      sc.at_series(st, c, bed, row, cb);
    }
    r.stop_reason = sc.stop_rule(st, c);
    if (!r.stop_reason.empty()) {
      emit_series(st, c, bed_state(w.hosts, 0.0), cb);
      r.in_bed = r.inserted - r.discharged + r.reinserted;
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
    if (r.steps % guard_interval == 0) check_state(w, s.free.perturbed, r.steps, c);
    sc.after_step(st, c, cb);

    // Exited hosts keep falling freely below the exit line, out of reach of the bed, and
    // the bed's order in memory decays as it flows. Removing the one and re-sorting the
    // other renumber the sub-spheres, and so cost a neighbour-list build: do both at once
    // (regroup), when the list is most of the way to a rebuild of its own anyway, so they
    // cost almost no extra builds. Re-sort every sort_interval_builds builds (the count
    // of builds is part of the state, so a resumed run re-sorts at the same steps).
    const bool exits_pending = st.pending_since >= 0;
    const bool sort_due = s.list.builds % sort_interval_builds == sort_interval_builds - 1;
    if ((exits_pending || sort_due) && w.hosts.size() > 0 && s.staleness > regroup_staleness) {
      regroup(st, c);
      st.pending_since = -1;
    }
    if (cb.progress && r.steps % 256 == 0)
      cb.progress({st.phase, w.time, r.t_open, r.inserted - r.discharged + r.reinserted, r.discharged, r.inserted,
                   r.steps});
  }
  // The caller may read or checkpoint this state: make sure it is whole and a good one.
  sync_subspheres(w, s);
  if (!st.done) check_state(w, s.free.perturbed, r.steps, c);
}

RunResult run_to_end(const ResolvedCase& c, const RunCallbacks& cb) {
  RunState st = start_run(c);
  advance_run(st, c, cb);
  return st.result;
}

}  // namespace sipdem
