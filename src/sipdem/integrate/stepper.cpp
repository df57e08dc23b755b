#include "sipdem/integrate/stepper.hpp"

#include "sipdem/integrate/host_integration.hpp"

namespace sipdem {

namespace {
void compute_forces(World& w, Stepper& s) {
  const bool siphpm = s.model == Model::siphpm;
  s.contacts = compute_contact_forces(w, s.list, s.rotations, s.contact, s.dt, s.drag,
                                      siphpm ? SubSphereMotion::free : SubSphereMotion::slaved,
                                      siphpm && s.siphpm.reaction ? &s.reaction : nullptr, s.pair_forces);
}

// The per-sub-sphere force sums are kept for the list's forced set alone (the contact
// stage and the gather write no others, and the siphpm update reads no others): a new
// list zeroes those of the sub-spheres outside it, so one that enters the set later
// starts from zero. A sub-sphere that touched something at the last contact stage is
// still listed (it moved far less than the skin since), so no force is lost.
void clear_unforced_sums(World& w, const NeighborList& list) {
  const Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  const long n = static_cast<long>(h.size());
#pragma omp parallel for schedule(static, 16)
  for (long il = 0; il < n; ++il) {
    const size_t i = static_cast<size_t>(il);
    int32_t k = list.forced_begin[i];
    for (int32_t m = h.sub_begin[i]; m < h.sub_begin[i] + h.sub_count[i]; ++m) {
      if (k < list.forced_begin[i + 1] && list.forced_sub[static_cast<size_t>(k)] == m) {
        ++k;
        continue;
      }
      const size_t u = static_cast<size_t>(m);
      b.fx[u] = 0.0;
      b.fy[u] = 0.0;
      b.touching[u] = 0;
    }
  }
}
}  // namespace

void sync_subspheres(World& w, const Stepper& s) {
  const long n = static_cast<long>(w.hosts.size());
  const bool siphpm = s.model == Model::siphpm;
#pragma omp parallel for schedule(static)
  for (long il = 0; il < n; ++il) {
    const size_t i = static_cast<size_t>(il);
    place_subspheres_rigidly(w, i, i + 1);
    if (!siphpm) continue;
    DeviationReader read(w, s.siphpm);
    SubSpheres& b = w.subs;
    for (int32_t mi = w.hosts.sub_begin[i]; mi < w.hosts.sub_begin[i] + w.hosts.sub_count[i]; ++mi) {
      const size_t m = static_cast<size_t>(mi);
      const Deviation d = read(m);
      b.x[m] += d.z.x;
      b.y[m] += d.z.y;
      b.vx[m] += d.zv.x;
      b.vy[m] += d.zv.y;
    }
  }
}

void rebuild_neighbors(World& w, Stepper& s, const std::vector<int32_t>* sub_map) {
  sync_subspheres(w, s);  // the cell list bins the sub-spheres where they are now
  std::swap(s.list, s.spare);
  build_neighbor_list(w, s.neighbor, s.spare, s.list, sub_map);
  s.list.deviation_ref = s.max_deviation;
  if (s.model == Model::siphpm) {
    clear_unforced_sums(w, s.list);
    assign_stepped_subspheres(w, s.list, s.siphpm);
  }
}

void prepare(World& w, Stepper& s) {
  if (s.model == Model::siphpm) allocate_free_state(w);
  rebuild_neighbors(w, s);
  compute_host_rotations(w.hosts, s.rotations);
  if (s.model == Model::siphpm) {  // each sub-sphere starts with its anchor's velocity, no restoring impulse yet
    w.subs.prev_vx = w.subs.vx;
    w.subs.prev_vy = w.subs.vy;
    for (auto* v : {&s.reaction.fx, &s.reaction.fy, &s.reaction.torque}) v->assign(w.hosts.size(), 0.0);
  }
  compute_forces(w, s);
}

void step(World& w, Stepper& s) {
  Hosts& h = w.hosts;
  kick_drift_hosts(h, 0.5 * s.dt, s.dt);
  w.time += s.dt;  // the poses, and below the deviations, are those of the step's end
  compute_host_rotations(h, s.rotations);
  // No sub-sphere is placed here: the contact stage places the listed ones from the host
  // poses (and the deviations this advances, siphpm), sync_subspheres all of them on demand.
  if (s.model == Model::siphpm)
    s.max_deviation = advance_subspheres_siphpm(w, s.list, s.rotations, s.siphpm, s.dt, s.reaction);
  s.staleness = list_staleness(w, s.list, s.max_deviation);
  if (s.staleness > 1.0) {  // some sub-sphere may have moved more than skin/2
    rebuild_neighbors(w, s);
    s.staleness = list_staleness(w, s.list, s.max_deviation);
  }
  compute_forces(w, s);
  kick_hosts(h, 0.5 * s.dt);
}

}  // namespace sipdem
