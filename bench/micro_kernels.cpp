// Micro-benchmarks (Google Benchmark) of the hot kernels: the contact law as a pure
// function, the whole contact stage, and the neighbour-list build, on a hopper bed of
// 2000 hexagons (60000 sub-spheres) taken after 8000 steps of filling, when the lower
// bed is in contact. Throughput figures of whole runs come from `sipdem bench`.
#include <benchmark/benchmark.h>
#include <omp.h>

#include "sipdem/physics/contact_law.hpp"
#include "sipdem/scenario/hopper_run.hpp"

namespace {

using namespace sipdem;

HopperState& bed() {
  static HopperState st = [] {
    omp_set_num_threads(1);
    const ResolvedCase c = resolve(HopperCase{});
    HopperState s = start_hopper(c);
    advance_hopper(s, c, {}, 8000);
    return s;
  }();
  return st;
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

void BM_ContactStage(benchmark::State& state) {
  HopperState& st = bed();
  omp_set_num_threads(static_cast<int>(state.range(0)));
  for (auto _ : state)
    compute_contact_forces(st.world, st.stepper.list, st.stepper.contact, st.stepper.dt, 0.0, SubSphereMotion::slaved,
                           false, st.stepper.pair_forces);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(st.world.subs.size()));
  state.counters["pairs"] = static_cast<double>(st.stepper.list.pair_count());
}
BENCHMARK(BM_ContactStage)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_NeighborBuild(benchmark::State& state) {
  HopperState& st = bed();
  omp_set_num_threads(static_cast<int>(state.range(0)));
  NeighborList out;
  for (auto _ : state) build_neighbor_list(st.world, st.stepper.neighbor, st.stepper.list, out);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(st.world.subs.size()));
}
BENCHMARK(BM_NeighborBuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
