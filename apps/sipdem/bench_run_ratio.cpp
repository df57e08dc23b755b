#include "bench_run_ratio.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.hpp"
#include "sipdem/io/checkpoint.hpp"
#include "sipdem/scenario/run.hpp"

namespace sipdem::cli {

namespace {

// The two sides compared: a name, the --set keys that make it and its threads (0: the case's).
struct Side {
  std::string name;
  std::vector<std::string> sets;
  int threads = 0;
};
constexpr std::array<Phase, 3> phases = {Phase::fill, Phase::settle, Phase::discharge};

// Wall and simulated seconds spent in one phase by one model.
struct PhaseCost {
  double wall = 0.0, simulated = 0.0;
  double per_simulated_second() const { return wall / simulated; }
};

// One slice of a run: its wall seconds, the simulated seconds it covered (charged to the
// phase the slice began in: a slice is a few hundredths of a simulated second), and its
// steps (fewer than asked in the slice that ends the run).
struct Slice {
  double wall = 0.0, simulated = 0.0;
  int64_t steps = 0;
};

Slice timed_slice(RunState& st, const ResolvedCase& c, int steps) {
  const double t0 = st.world.time;
  const int64_t n0 = st.result.steps;
  const auto w0 = std::chrono::steady_clock::now();
  advance_run(st, c, {}, steps);
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(), st.world.time - t0,
          st.result.steps - n0};
}

// The two sides compared: rigid sub-spheres against siphpm or against spheropolygons, the
// case on one thread against its own threads, or the case against itself with `against`.
std::array<Side, 2> compared_sides(Compared compared, const std::vector<std::string>& against) {
  switch (compared) {
    case Compared::overrides:
      return {Side{"case", {}}, Side{"against", against}};
    case Compared::representation:
      return {Side{"rigid", {"particles.representation=subspheres", "subspheres.model=rigid"}},
              Side{"spheropolygon", {"particles.representation=spheropolygon"}}};
    case Compared::threads:
      return {Side{"1 thread", {}, 1}, Side{"", {}, 0}};  // named once the case's count is known
    case Compared::model:
      break;
  }
  return {Side{"rigid", {"subspheres.model=rigid"}}, Side{"siphpm", {"subspheres.model=siphpm"}}};
}

}  // namespace

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int run_ratio_case(const std::string& path, const std::vector<std::string>& sets, int slice_steps, Compared compared,
                   const std::vector<std::string>& against) {
  std::array<Side, 2> models = compared_sides(compared, against);
  for (const std::string& s : sets)
    for (const Side& side : models)
      for (const std::string& side_set : side.sets)
        if (s.rfind(side_set.substr(0, side_set.find('=')), 0) == 0) {
          fmt::print(stderr, "error: --set {}: --ratio-case sets {} on a side itself; drop that --set\nnothing "
                             "was written.\n", s, side_set.substr(0, side_set.find('=')));
          return exit_bad_input;
        }
  std::array<ResolvedCase, 2> c;
  for (size_t m = 0; m < models.size(); ++m) {
    std::vector<std::string> with_model = sets;
    with_model.insert(with_model.end(), models[m].sets.begin(), models[m].sets.end());
    LoadedCase lc = load_case(path, with_model);
    if (!lc.ok()) return report_errors(lc);
    c[m] = std::move(lc.resolved);
  }
  const int case_threads = c[0].def.simulation.threads > 0 ? c[0].def.simulation.threads : omp_get_num_procs();
  if (compared == Compared::threads) {
    if (case_threads == 1) {
      fmt::print(stderr, "error: --compare threads: the case runs on 1 thread (simulation.threads, or a 1-core "
                         "machine); set simulation.threads to 2 or more\nnothing was written.\n");
      return exit_bad_input;
    }
    models[1].name = fmt::format("{} threads", case_threads);
  }
  const std::array<int, 2> threads{models[0].threads > 0 ? models[0].threads : case_threads,
                                   models[1].threads > 0 ? models[1].threads : case_threads};
  const std::string &a = models[0].name, &b = models[1].name;
  const std::string thread_words =
      compared == Compared::threads ? "" : fmt::format(", {} thread(s)", case_threads);
  fmt::print("sipdem bench --ratio-case {}: {} particles{}; {} and {} run to their ends in one "
             "process, slices of {} steps in turn (dt {:.4g} s and {:.4g} s)\n",
             path, c[0].def.particles.count, thread_words, a, b, slice_steps, c[0].dt, c[1].dt);
  if (compared == Compared::overrides) fmt::print("against: the case with --set {}\n", fmt::join(against, " --set "));
  std::fflush(stdout);  // before the progress lines on stderr

  std::array<std::optional<RunState>, 2> st;
  std::array<std::array<PhaseCost, phases.size()>, 2> cost{};
  std::vector<double> pair_ratios;  // of the rounds where both models took a slice
  try {
    for (size_t m = 0; m < models.size(); ++m) st[m].emplace(start_run(c[m]));
    auto last_note = std::chrono::steady_clock::now();
    for (int round = 0; !st[0]->done || !st[1]->done; ++round) {
      // rigid first in even rounds, siphpm first in odd ones
      std::array<std::optional<Slice>, 2> slice;
      for (size_t k = 0; k < models.size(); ++k) {
        const size_t m = round % 2 == 0 ? k : 1 - k;
        if (st[m]->done) continue;
        const Phase phase = st[m]->phase;
        omp_set_num_threads(threads[m]);
        slice[m] = timed_slice(*st[m], c[m], slice_steps);
        PhaseCost& pc = cost[m][static_cast<size_t>(phase)];
        pc.wall += slice[m]->wall;
        pc.simulated += slice[m]->simulated;
      }
      if (slice[0] && slice[1] && slice[0]->steps == slice_steps && slice[1]->steps == slice_steps)
        pair_ratios.push_back((slice[1]->wall / slice[1]->simulated) / (slice[0]->wall / slice[0]->simulated));
      if (std::chrono::steady_clock::now() - last_note > std::chrono::seconds(10)) {
        last_note = std::chrono::steady_clock::now();
        fmt::print(stderr, "  t = {:.3f} s {} ({}), {:.3f} s {} ({}): {} / {} {:.2f} so far\n", st[0]->world.time, a,
                   to_string(st[0]->phase), st[1]->world.time, b, to_string(st[1]->phase), b, a,
                   pair_ratios.empty() ? 0.0 : median(pair_ratios));
      }
    }
  } catch (const NumericalFailure& e) {
    fmt::print(stderr, "error: numerical failure: {}\n", e.what());
    return exit_runtime;
  }

  std::array<PhaseCost, 2> total{};
  for (size_t m = 0; m < models.size(); ++m)
    for (const PhaseCost& p : cost[m]) {
      total[m].wall += p.wall;
      total[m].simulated += p.simulated;
    }
  fmt::print("{:<10} {:>14} {:>12} {:>14} {:>12} {:>14}\n", "phase", a + " sim (s)", "wall (s)", b + " sim (s)",
             "wall (s)", b + "/" + a);
  for (size_t p = 0; p < phases.size(); ++p) {
    const PhaseCost &r = cost[0][p], &s = cost[1][p];
    if (r.simulated <= 0.0 || s.simulated <= 0.0) continue;  // a phase one run never reached
    fmt::print("{:<10} {:>14.4f} {:>12.2f} {:>14.4f} {:>12.2f} {:>14.2f}\n", to_string(phases[p]), r.simulated,
               r.wall, s.simulated, s.wall, s.per_simulated_second() / r.per_simulated_second());
  }
  for (size_t m = 0; m < models.size(); ++m) {
    const RunResult& res = st[m]->result;
    fmt::print("{}: {} at t = {:.4f} s, {} of {} particles discharged, {} steps, {:.1f} s wall\n",
               models[m].name, res.stop_reason, res.t_end, res.discharged, res.inserted, res.steps,
               total[m].wall);
  }
  if (compared == Compared::threads) {
    // the same run on any thread count, bit for bit: a difference is an engine defect
    const bool same = encode_checkpoint(0, *st[0], {}) == encode_checkpoint(0, *st[1], {});
    fmt::print("the two runs end {}\n", same ? "bit for bit alike" : "DIFFERENT: the result depends on the thread count");
    if (!same) return exit_runtime;
  }
  fmt::print("wall time per simulated second, {} / {}, whole runs{}, slices in turn: {:.2f} "
             "(median of {} slice pairs {:.2f}, slices {:.2f}-{:.2f})\n",
             b, a, thread_words, total[1].per_simulated_second() / total[0].per_simulated_second(), pair_ratios.size(),
             pair_ratios.empty() ? 0.0 : median(pair_ratios),
             pair_ratios.empty() ? 0.0 : *std::min_element(pair_ratios.begin(), pair_ratios.end()),
             pair_ratios.empty() ? 0.0 : *std::max_element(pair_ratios.begin(), pair_ratios.end()));
  return exit_ok;
}

}  // namespace sipdem::cli
