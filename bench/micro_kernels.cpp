// Micro-benchmarks (Google Benchmark) of the hot kernels: the contact law as a pure
// function, the whole contact stage (rigid, siphpm and spheropolygon), the siphpm sub-sphere
// update and the neighbour-list build, on a hopper bed of 2000 hexagons (60000 sub-spheres)
// taken after 16000 steps of filling, when the lower bed is in contact (the spheropolygons
// after 48000, a settled bed). Throughput figures of whole runs come from `sipdem bench`.
#include <benchmark/benchmark.h>
#include <omp.h>

#include "sipdem/physics/contact_law.hpp"
#include "sipdem/physics/spheropolygon_forces.hpp"
#include "sipdem/scenario/run.hpp"

namespace {

using namespace sipdem;

RunState make_bed(Model model, Representation representation = Representation::subspheres, int64_t steps = 16000) {
  omp_set_num_threads(1);
  HopperCase d;
  d.subspheres.model = model;
  d.particles.representation = representation;
  const ResolvedCase c = resolve(d);
  RunState s = start_run(c);
  advance_run(s, c, {}, steps);
  return s;
}

RunState& bed(Model model = Model::rigid) {
  static RunState rigid = make_bed(Model::rigid);
  if (model == Model::rigid) return rigid;
  static RunState siphpm = make_bed(Model::siphpm);
  return siphpm;
}

RunState& spheropolygon_bed() {
  static RunState bed = make_bed(Model::rigid, Representation::spheropolygon, 48000);
  return bed;
}

void BM_ContactLaw(benchmark::State& state) {
  const ContactCoefficients c{4000.0, 4000.0, 0.05, 0.05, 0.5};
  double xi = 0.0, overlap = 1e-6;
  Vec2 v{0.01, -0.02};
  for (auto _ : state) {
    const ContactForce f = contact_force(c, {0.6, 0.8}, overlap, v, 8e-6, xi);
    benchmark::DoNotOptimize(f);
    overlap += 1e-12;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ContactLaw);

// Arg 0: threads; arg 1: 0 rigid (slaved sub-spheres), 1 siphpm (free). Under siphpm no
// update runs between the calls to clear the sub-sphere sums the stage expects at zero
// (stepper.cpp), so their j-side shares pile up from call to call: the same work.
void BM_ContactStage(benchmark::State& state) {
  const bool free = state.range(1) != 0;
  RunState& st = bed(free ? Model::siphpm : Model::rigid);
  omp_set_num_threads(static_cast<int>(state.range(0)));
  for (auto _ : state)
    compute_contact_forces(st.world, st.stepper.list, st.stepper.rotations, st.stepper.contact, st.stepper.dt, 0.0, 0.0,
                           free ? &st.stepper.free : nullptr, nullptr, st.stepper.pair_forces);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(st.world.subs.size()));
  state.counters["pairs"] = static_cast<double>(st.stepper.list.pair_count());
}
BENCHMARK(BM_ContactStage)->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);

// The spheropolygon contact stage: the cores placed at the poses, then every listed host pair
// and host-wall pair collided and its manifold's forces summed (arg: threads).
void BM_SpheropolygonContactStage(benchmark::State& state) {
  RunState& st = spheropolygon_bed();
  omp_set_num_threads(static_cast<int>(state.range(0)));
  Stepper& s = st.stepper;
  ContactStats stats;
  for (auto _ : state) {
    place_cores(st.world, s.rotations, s.cores);
    stats = compute_spheropolygon_forces(st.world, s.list, s.cores, s.contact, s.dt, 0.0, 0.0, s.pair_forces);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(st.world.hosts.size()));
  state.counters["pairs"] = static_cast<double>(s.list.pair_count());
  state.counters["contacts"] = static_cast<double>(stats.contacts);
}
BENCHMARK(BM_SpheropolygonContactStage)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The siphpm sub-sphere update (eq. 4, 7), one step's worth: every host's free response
// and every perturbed sub-sphere. The contact stage runs between the timed updates, as in
// a step, so the forces and the perturbed set stay those of a bed (the hosts do not move,
// and the offsets settle towards their static values).
void BM_SiphpmUpdate(benchmark::State& state) {
  RunState& st = bed(Model::siphpm);
  omp_set_num_threads(static_cast<int>(state.range(0)));
  Stepper& s = st.stepper;
  compute_host_rotations(st.world.hosts, s.rotations);
  int64_t perturbed = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(advance_subspheres_siphpm(st.world, s.free, s.rotations, s.siphpm, s.dt, s.reaction,
                                                       s.propagators, s.list.host_work));
    state.PauseTiming();
    for (int32_t n : s.free.perturbed.count) perturbed += n;
    compute_contact_forces(st.world, s.list, s.rotations, s.contact, s.dt, 0.0, 0.0, &s.free, nullptr, s.pair_forces);
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(st.world.subs.size()));
  state.counters["perturbed"] = static_cast<double>(perturbed) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SiphpmUpdate)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_NeighborBuild(benchmark::State& state) {
  RunState& st = bed();
  omp_set_num_threads(static_cast<int>(state.range(0)));
  NeighborList out;
  for (auto _ : state) build_neighbor_list(st.world, st.stepper.neighbor, st.stepper.list, out);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(st.world.subs.size()));
}
BENCHMARK(BM_NeighborBuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
