#include "sipdem/integrate/stepper.hpp"

#include "sipdem/integrate/host_integration.hpp"

namespace sipdem {

namespace {
void compute_forces(World& w, Stepper& s) {
  const bool siphpm = s.model == Model::siphpm;
  s.contacts = compute_contact_forces(w, s.list, s.contact, s.dt, s.drag,
                                      siphpm ? SubSphereMotion::free : SubSphereMotion::slaved,
                                      siphpm && s.siphpm.reaction, s.pair_forces);
}

void place_all_subspheres(World& w) {
  const long n = static_cast<long>(w.hosts.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) place_subspheres_rigidly(w, static_cast<size_t>(i), static_cast<size_t>(i) + 1);
}
}  // namespace

void sync_subspheres(World& w, const Stepper& s) {
  if (s.model == Model::rigid) place_all_subspheres(w);
}

void rebuild_neighbors(World& w, Stepper& s, const std::vector<int32_t>* sub_map) {
  sync_subspheres(w, s);  // the cell list bins the sub-spheres where they are now
  std::swap(s.list, s.spare);
  build_neighbor_list(w, s.neighbor, s.spare, s.list, sub_map);
  s.list.deviation_ref = s.max_deviation;
}

void prepare(World& w, Stepper& s) {
  if (s.model == Model::siphpm) allocate_free_state(w.subs);
  rebuild_neighbors(w, s);
  compute_forces(w, s);
}

void step(World& w, Stepper& s) {
  Hosts& h = w.hosts;
  kick_drift_hosts(h, 0.5 * s.dt, s.dt);
  // Slaved (rigid) sub-spheres are not moved here: the contact stage places the listed
  // ones from the host poses, and sync_subspheres places all of them on demand.
  if (s.model == Model::siphpm) s.max_deviation = advance_subspheres_siphpm(w, s.siphpm, s.dt);
  s.staleness = list_staleness(w, s.list, s.max_deviation);
  if (s.staleness > 1.0) {  // some sub-sphere may have moved more than skin/2
    rebuild_neighbors(w, s);
    s.staleness = list_staleness(w, s.list, s.max_deviation);
  }
  compute_forces(w, s);
  kick_hosts(h, 0.5 * s.dt);
  w.time += s.dt;
}

}  // namespace sipdem
