// sipdem run: one hopper discharge, with its result files and console progress.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "sipdem/io/output_files.hpp"
#include "sipdem/io/progress.hpp"
#include "sipdem/io/summary.hpp"
#include "sipdem/scenario/hopper_run.hpp"

namespace sipdem::cli {

namespace {

int run_case(const std::string& path, const std::string& out_dir, const std::vector<std::string>& sets, int threads) {
  LoadedCase lc = load_case(path, sets);
  if (!lc.ok()) return report_errors(lc);
  ResolvedCase& r = lc.resolved;
  const std::string dir = out_dir.empty() ? r.def.output.dir : out_dir;
  r.def.output.dir = dir;
  const int n_threads = threads > 0 ? threads : (r.def.simulation.threads > 0 ? r.def.simulation.threads : omp_get_num_procs());
  omp_set_num_threads(n_threads);

  fmt::print("sipdem run {}: {} {} x {}, model {}, base angle {} deg, orifice {} m\n", path, r.def.particles.count,
             r.def.particles.circle ? "circles" : fmt::format("{}-gons", r.def.particles.sides),
             r.decoration.subspheres.size(), to_string(r.def.subspheres.model), r.def.hopper.base_angle,
             r.def.hopper.orifice);
  fmt::print("  stiffness k_c = {:.4g} N/m ({})\n", r.k_c, r.k_c_reason);
  fmt::print("  dt = {:.4g} s ({})\n", r.dt, r.dt_reason);
  fmt::print("  threads {}, output {}\n", n_threads, dir);

  try {
    make_output_dir(dir);
    CsvFile series(dir + "/series.csv",
                   "t,phase,kinetic_energy,contacts,wall_contacts,max_overlap_over_ds,voidage,in_bed,discharged,"
                   "max_dzeta_over_ds,mean_dzeta_over_ds");
    CsvFile discharge(dir + "/discharge.csv", "t,discharged,discharged_mass,fraction");
    discharge.row("0,0,0,0");
    ProgressPrinter progress(stderr, r.def.simulation.end_time);
    HopperCallbacks cb;
    cb.series = [&](const SeriesRow& s) {
      series.row(fmt::format("{:.6f},{},{:.9g},{},{},{:.6g},{:.6f},{},{},{:.6g},{:.6g}", s.t, to_string(s.phase),
                             s.kinetic_energy, s.contacts, s.wall_contacts, s.max_overlap_ds, s.voidage, s.in_bed,
                             s.discharged, s.max_dzeta_ds, s.mean_dzeta_ds));
    };
    cb.exit = [&](const ExitEvent& e) {
      discharge.row(fmt::format("{:.6f},{},{:.9g},{:.6f}", e.t, e.discharged, e.mass, e.fraction));
    };
    cb.progress = [&](const Progress& p) { progress.update(p); };
    cb.note = [&](const std::string& s) {
      progress.finish();
      fmt::print("  {}\n", s);
    };
    const auto t0 = std::chrono::steady_clock::now();
    HopperResult res;
    try {
      res = run_hopper(r, cb);
    } catch (const NumericalFailure& e) {
      progress.finish();
      fmt::print(stderr, "error: numerical failure: {}\noutputs so far are in {}\n", e.what(), dir);
      return exit_runtime;
    }
    progress.finish();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    series.close();
    discharge.close();
    RunInfo info{wall, n_threads, static_cast<int>(r.def.particles.count * r.decoration.subspheres.size())};
    const nlohmann::json summary = summary_json(r, res, info);
    write_file_atomically(dir + "/summary.json", summary.dump(2) + "\n");

    fmt::print("done: {} ({}), {} of {} particles discharged, {} steps in {:.1f} s wall ({:.3g} sub-sphere-steps/s)\n",
               res.stop_reason, res.clogged ? "clogged" : "not clogged", res.discharged, res.inserted, res.steps, wall,
               summary["performance"]["subsphere_steps_per_second"].get<double>());
    if (!summary["flow_rate_particles_per_second"].is_null())
      fmt::print("flow rate {:.1f} particles/s = {:.4g} kg/s per metre of depth (fit of the 20-80 % discharge)\n",
                 summary["flow_rate_particles_per_second"].get<double>(),
                 summary["flow_rate_kg_per_second_per_metre"].get<double>());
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
  };
  auto o = std::make_shared<Options>();
  auto* run = app.add_subcommand("run", "run a hopper discharge case");
  run->add_option("case", o->case_path, "case file (TOML)")->required();
  run->add_option("--out", o->out_dir, "output directory (default: output.dir of the case)");
  run->add_option("--set", o->sets, "override a case key, e.g. --set hopper.base_angle=65");
  run->add_option("--threads", o->threads, "threads (default: simulation.threads, 0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  run->callback([o, &rc] { rc = run_case(o->case_path, o->out_dir, o->sets, o->threads); });
}

}  // namespace sipdem::cli
