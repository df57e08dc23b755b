#include "sipdem/integrate/stepper.hpp"

#include <algorithm>

#include "sipdem/integrate/host_integration.hpp"

namespace sipdem {

namespace {
// The forces of the current poses into the host sums; closing_half_dt > 0 then kicks each
// host as its sums are whole (the step's last stage).
void compute_forces(World& w, Stepper& s, double closing_half_dt) {
  if (s.representation == Representation::spheropolygon) {
    place_cores(w, s.rotations, s.cores);
    s.contacts =
        compute_spheropolygon_forces(w, s.list, s.cores, s.contact, s.dt, s.drag, closing_half_dt, s.pair_forces);
    return;
  }
  const bool siphpm = s.model == Model::siphpm;
  s.contacts = compute_contact_forces(w, s.list, s.rotations, s.contact, s.dt, s.drag, closing_half_dt,
                                      siphpm ? &s.free : nullptr, siphpm && s.siphpm.reaction ? &s.reaction : nullptr,
                                      s.pair_forces);
}

void place_all(World& w, const Stepper& s) {
  if (s.model == Model::siphpm) {
    place_subspheres_siphpm(w);
    return;
  }
  const long n = static_cast<long>(w.hosts.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) place_subspheres_rigidly(w, static_cast<size_t>(i), static_cast<size_t>(i) + 1);
}

}  // namespace

void sync_subspheres(World& w, const Stepper& s) { place_all(w, s); }

void rebuild_neighbors(World& w, Stepper& s, const std::vector<int32_t>* sub_map) {
  place_all(w, s);  // the cell list bins the sub-spheres where they are now
  std::swap(s.list, s.spare);
  build_neighbor_list(w, s.neighbor, s.spare, s.list, sub_map);
  s.list.deviation_ref = s.max_deviation;
  if (s.model == Model::siphpm) index_perturbed_subspheres(w, s.siphpm, s.free.perturbed);  // sub_map may renumber
}

void prepare(World& w, Stepper& s) {
  s.neighbor.manifold_history = s.representation == Representation::spheropolygon;
  if (s.model == Model::siphpm) allocate_free_state(w);
  rebuild_neighbors(w, s);
  compute_host_rotations(w.hosts, s.rotations);
  if (s.model == Model::siphpm) {  // each sub-sphere starts with its anchor's velocity, no restoring impulse yet
    for (size_t m = 0; m < w.subs.size(); ++m) w.subs.prev_v[m] = {w.subs.vx[m], w.subs.vy[m]};
    // the contact stage fills the force sums from zero (in a step the update clears them)
    for (FreeSubSphereState& o : w.subs.free_sub_state) o.force = {};
    std::fill(w.subs.touching.begin(), w.subs.touching.end(), 0);
    for (auto* v : {&s.reaction.fx, &s.reaction.fy, &s.reaction.torque}) v->assign(w.hosts.size(), 0.0);
    compute_free_frames(w, s.rotations, s.free.frames);  // in a step the update fills them
  }
  compute_forces(w, s, 0.0);
}

void step(World& w, Stepper& s) {
  const HostDisplacement moved = kick_drift_hosts(w.hosts, 0.5 * s.dt, s.dt, s.list, s.rotations);
  w.time += s.dt;  // the poses, and below the deviations, are those of the step's end
  // No sub-sphere is placed here: the contact stage places the listed ones from the host
  // poses (siphpm: from the free frames and placement offsets this update writes),
  // sync_subspheres all of them on demand.
  if (s.model == Model::siphpm)
    s.max_deviation = advance_subspheres_siphpm(w, s.free, s.rotations, s.siphpm, s.dt, s.reaction, s.propagators,
                                               s.list.host_work);
  s.staleness = moved.staleness(s.list, s.max_deviation);
  if (s.staleness > 1.0) {  // some unlisted pair may have closed its gap by the skin
    rebuild_neighbors(w, s);
    s.staleness = HostDisplacement{}.staleness(s.list, s.max_deviation);  // no host has moved since
  }
  compute_forces(w, s, 0.5 * s.dt);
}

}  // namespace sipdem
