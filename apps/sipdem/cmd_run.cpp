// sipdem run: one hopper discharge, with its result files and console progress.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "run_checkpoints.hpp"
#include "sipdem/io/checkpoint_files.hpp"
#include "sipdem/io/output_dir.hpp"
#include "sipdem/io/output_files.hpp"
#include "sipdem/io/progress.hpp"
#include "sipdem/io/run_outputs.hpp"
#include "sipdem/scenario/run.hpp"
#include "stop_signals.hpp"

namespace sipdem::cli {

namespace {

// Output safety before anything is written: a fresh or empty directory is used as is; a
// directory holding files needs --force (the previous run's files are removed) or
// --resume (its newest valid checkpoint is loaded into `resumed`). Returns exit_ok or the
// exit code to stop with.
int claim_output_dir(const std::string& dir, bool resume, bool force, uint64_t fingerprint,
                     std::optional<Checkpoint>& resumed, std::string& resumed_from) {
  try {
    const std::vector<std::string> entries = output_dir_entries(dir);
    if (resume) {
      std::vector<std::string> refused;
      resumed = newest_valid_checkpoint(dir, fingerprint, refused, resumed_from);
      for (const std::string& why : refused)
        fmt::print(stderr, "{}: {}\n", resumed ? "warning: passed over checkpoint" : "error: cannot resume from", why);
      if (!resumed) {
        if (refused.empty())
          fmt::print(stderr, "error: --resume: no checkpoint in {}; expected checkpoint_*.sdck from an earlier run "
                             "of this case: run without --resume to start it\n", dir);
        else
          fmt::print(stderr, "error: --resume: no usable checkpoint in {}; start the run again with --force\n", dir);
        return exit_bad_input;
      }
      if (const std::string shortfall = outputs_short_of(dir, *resumed, resumed_from); !shortfall.empty()) {
        fmt::print(stderr, "error: --resume: {}: the outputs do not belong to this checkpoint; start the run again "
                           "with --force\n", shortfall);
        return exit_bad_input;
      }
    } else if (!entries.empty()) {
      if (!force) {
        fmt::print(stderr, "error: --out {}: the output directory is not empty ({} entries, e.g. {}); expected a new "
                           "or empty directory: use --resume to continue its run from the last checkpoint, --force "
                           "to overwrite it, or another --out\n", dir, entries.size(), entries.front());
        return exit_bad_input;
      }
      remove_previous_outputs(dir);
    }
  } catch (const OutputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_bad_input;
  }
  return exit_ok;
}

int run_case(const std::string& path, const std::string& out_dir, const std::vector<std::string>& sets, int threads,
             bool resume, bool force) {
  LoadedCase lc = load_case(path, sets);
  if (!lc.ok()) return report_errors(lc);
  ResolvedCase& r = lc.resolved;
  const std::string dir = out_dir.empty() ? r.def.output.dir : out_dir;
  r.def.output.dir = dir;
  ThreadChoice thread_plan = thread_choice(threads > 0 ? threads : r.def.simulation.threads, omp_get_num_procs());

  fmt::print("sipdem run {}: {} {} x {}, model {}, base angle {} deg, orifice {} m\n", path, r.def.particles.count,
             shape_name(r.def.particles) + "s",
             r.decoration.subspheres.size(), to_string(r.def.subspheres.model), r.def.hopper.base_angle,
             r.def.hopper.orifice);
  fmt::print("  stiffness k_c = {:.4g} N/m ({})\n", r.k_c, r.k_c_reason);
  fmt::print("  dt = {:.4g} s ({})\n", r.dt, r.dt_reason);
  fmt::print("  threads {}, output {}\n", describe(thread_plan), dir);

  const uint64_t fingerprint = case_fingerprint(r);
  std::optional<Checkpoint> resumed;
  std::string resumed_from;
  if (const int rc = claim_output_dir(dir, resume, force, fingerprint, resumed, resumed_from); rc != exit_ok) return rc;
  if (resumed)
    fmt::print("  resuming from {}: t = {:.6f} s, step {}, phase {}\n", resumed_from, resumed->state.world.time,
               resumed->state.result.steps, to_string(resumed->state.phase));
  install_stop_handlers();

  try {
    RunOutputs outputs(dir, r, resumed ? &resumed->outputs : nullptr);
    ProgressPrinter progress(stderr, r.def.simulation.end_time);
    RunCallbacks cb;
    outputs.attach(cb);
    cb.progress = [&](const Progress& p) { progress.update(p); };
    cb.note = [&](const std::string& s) {
      progress.finish();
      fmt::print("  {}\n", s);
    };
    const auto t0 = std::chrono::steady_clock::now();
    const CheckpointPlan plan{dir, r.def.output.checkpoint_interval, r.def.output.checkpoint_wall_interval,
                              fingerprint, [&] { return outputs.sync(); }};
    std::optional<RunState> state;
    DriveEnd end;
    try {
      state.emplace(resumed ? std::move(resumed->state) : start_run(r));
      resumed.reset();
      end = drive_hopper(*state, r, cb, plan, thread_plan);
    } catch (const NumericalFailure& e) {
      progress.finish();
      const std::vector<std::string> kept = list_checkpoints(dir);
      fmt::print(stderr, "error: numerical failure: {}\noutputs so far are in {}{}\n", e.what(), dir,
                 kept.empty() ? "" : fmt::format("; the last good checkpoint is {}", kept.front()));
      return exit_runtime;
    }
    progress.finish();
    if (end.signal) {
      fmt::print(stderr, "stopped by signal {} at t = {:.6f} s (step {}): checkpoint {}; continue with: sipdem run {} "
                         "--out {} --resume\n",
                 end.signal, state->world.time, state->result.steps, end.last_checkpoint, path, dir);
      return exit_code_for_signal(end.signal);
    }
    const RunResult& res = state->result;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const RunInfo info = run_info(wall, thread_plan, static_cast<int>(r.def.particles.count * r.decoration.subspheres.size()));
    int averaged = 0;
    const nlohmann::json summary = outputs.finish(r, res, info, averaged);
    if (r.def.output.frame_interval > 0.0) {
      fmt::print("frames: {}/particles.pvd (ParaView), {}/snapshots/*.png; {}\n", dir, dir,
                 averaged > 0 ? fmt::format("mean fields over {} frames of the 20-80 % discharge in {}/fields_mean.vti",
                                            averaged, dir)
                              : "no frame in the 20-80 % discharge, so no fields_mean.vti");
    }

    fmt::print("done: {} ({}), {} of {} particles discharged, {} steps in {:.1f} s wall ({:.3g} sub-sphere-steps/s)\n",
               res.stop_reason, res.clogged ? "clogged" : "not clogged", res.discharged, res.inserted, res.steps, wall,
               summary["performance"]["subsphere_steps_per_second"].get<double>());
    if (!summary["flow_rate_particles_per_second"].is_null())
      fmt::print("flow rate {:.1f} particles/s = {:.4g} kg/s per metre of depth (fit of the 20-80 % discharge)\n",
                 summary["flow_rate_particles_per_second"].get<double>(),
                 summary["flow_rate_kg_per_second_per_metre"].get<double>());
    if (r.def.clogging.unclog != Unclog::none) {
      const nlohmann::json& cl = summary["clogging"];
      const std::string mean = cl["mean_avalanche_size"].is_null()
                                   ? ""
                                   : fmt::format(", mean size {:.4g} particles", cl["mean_avalanche_size"].get<double>());
      fmt::print("clogging: {} avalanches{}; {}/avalanches.csv\n", cl["avalanches"].get<int>(), mean, dir);
    }
    fmt::print("results: {}/summary.json, {}/discharge.csv, {}/series.csv\n", dir, dir, dir);
  } catch (const OutputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_runtime;
  }
  return exit_ok;
}

}  // namespace

void add_run_command(CLI::App& app, int& rc) {
  struct Options {
    std::string case_path, out_dir;
    std::vector<std::string> sets;
    int threads = 0;
    bool resume = false, force = false;
  };
  auto o = std::make_shared<Options>();
  auto* run = app.add_subcommand("run", "run a hopper discharge case");
  run->add_option("case", o->case_path, "case file (TOML)")->required();
  run->add_option("--out", o->out_dir, "output directory (default: output.dir of the case)");
  run->add_option("--set", o->sets, "override a case key, e.g. --set hopper.base_angle=65");
  run->add_option("--threads", o->threads, "threads (default: simulation.threads, whose 0 means 1 or all cores, chosen by timing)")
      ->check(CLI::NonNegativeNumber);
  auto* resume = run->add_flag("--resume", o->resume,
                               "continue the run in the output directory from its newest valid checkpoint");
  run->add_flag("--force", o->force, "overwrite the files of an earlier run in the output directory")
      ->excludes(resume);
  run->callback([o, &rc] { rc = run_case(o->case_path, o->out_dir, o->sets, o->threads, o->resume, o->force); });
}

}  // namespace sipdem::cli
