// sipdem: the command-line program. Thin: parses arguments, calls the library, writes
// the result files, and maps failures to exit codes (0 ok, 1 runtime failure, 2 bad input).
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "sipdem/geometry/decoration.hpp"
#include "sipdem/io/case_file.hpp"
#include "sipdem/io/output_files.hpp"
#include "sipdem/io/progress.hpp"
#include "sipdem/io/summary.hpp"
#include "sipdem/scenario/hopper_run.hpp"

namespace {

using namespace sipdem;

constexpr int exit_ok = 0, exit_runtime = 1, exit_bad_input = 2;

int report_errors(const LoadedCase& c) {
  for (const CaseError& e : c.errors) fmt::print(stderr, "error: {}\n", e.text());
  fmt::print(stderr, "nothing was written.\n");
  return exit_bad_input;
}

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

int check_case(const std::string& path, const std::vector<std::string>& sets) {
  const LoadedCase lc = load_case(path, sets);
  if (!lc.ok()) return report_errors(lc);
  fmt::print("# {} is valid. Resolved settings:\n{}", path, describe_resolved(lc.resolved));
  return exit_ok;
}

int print_shape(int sides, bool circle, double area, double ds, const std::string& placement) {
  const ShapeDef shape{circle ? 0 : sides, area};
  const ShapeProperties p = shape_properties(shape);
  const Decoration d = decorate(shape, ds, placement == "inset" ? Placement::inset : Placement::on_border);
  fmt::print("shape                 {}\n", circle ? "circle" : fmt::format("regular {}-gon", sides));
  fmt::print("area                  {:.6g} m^2\n", p.area);
  fmt::print("circumradius          {:.6g} m\n", p.circumradius);
  fmt::print("inradius              {:.6g} m\n", p.inradius);
  if (!circle) fmt::print("side                  {:.6g} m\n", p.side);
  fmt::print("perimeter             {:.6g} m\n", p.perimeter);
  fmt::print("equivalent diameter   {:.6g} m  (sqrt(4A/pi))\n", p.equivalent_diameter);
  fmt::print("hydraulic diameter    {:.6g} m  (4A/P)\n", p.hydraulic_diameter);
  fmt::print("roundness             {:.6f}  (4 pi A / P^2)\n", p.roundness);
  fmt::print("polar moment / area   {:.6g} m^2  (J/A about the centroid)\n", p.polar_moment_per_area);
  fmt::print("sub-spheres           {} of diameter {:.6g} m, {} ({} per side)\n", d.subspheres.size(),
             circle ? 2.0 * p.circumradius : ds, circle ? "one disc" : placement, d.per_side);
  fmt::print("bounding radius       {:.6g} m\n", d.max_reach);
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // keep our lines in order with the progress on stderr
  CLI::App app{"sipdem: discrete element simulation of 2D polygon and disc flows (SIPHPM)", "sipdem"};
  app.require_subcommand(1);

  std::string case_path, out_dir;
  std::vector<std::string> sets;
  int threads = 0;
  auto* run = app.add_subcommand("run", "run a hopper discharge case");
  run->add_option("case", case_path, "case file (TOML)")->required();
  run->add_option("--out", out_dir, "output directory (default: output.dir of the case)");
  run->add_option("--set", sets, "override a case key, e.g. --set hopper.base_angle=65");
  run->add_option("--threads", threads, "threads (default: simulation.threads, 0 = all cores)")->check(CLI::NonNegativeNumber);

  auto* check = app.add_subcommand("check", "validate a case file and print the resolved settings");
  check->add_option("case", case_path, "case file (TOML)")->required();
  check->add_option("--set", sets, "override a case key");

  int sides = 6;
  double area = 6.5e-6, ds = 3.6e-4;
  bool circle = false;
  std::string placement = "on_border";
  auto* shape = app.add_subcommand("shape", "print the properties of a particle shape");
  shape->add_option("--sides", sides, "polygon sides (3..64)")->check(CLI::Range(3, 64));
  shape->add_flag("--circle", circle, "a circle instead of a polygon");
  shape->add_option("--area", area, "area, m^2")->check(CLI::PositiveNumber);
  shape->add_option("--ds", ds, "sub-sphere diameter, m")->check(CLI::PositiveNumber);
  shape->add_option("--placement", placement, "on_border or inset")->check(CLI::IsMember({"on_border", "inset"}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? exit_ok : exit_bad_input;
  }
  if (*run) return run_case(case_path, out_dir, sets, threads);
  if (*check) return check_case(case_path, sets);
  if (*shape) return print_shape(sides, circle, area, ds, placement);
  return exit_bad_input;
}
