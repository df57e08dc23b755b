// sipdem study roundness|beverloo|fidelity|clogging|profiles: a whole study as ordinary runs, resumable, spread over
// --jobs processes and MPI ranks, aggregated into tables, plots and a report.
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.hpp"
#include "study_driver.hpp"

namespace sipdem::cli {

namespace {

using study::StudyKind;
using study::StudySettings;

struct StudyOptions {
  std::string preset, study_file, model;
  StudyRunOptions run;
  std::vector<std::string> shapes, sets, configurations;
  std::vector<double> angles, orifices;
  int repeats = 0, count = 0, avalanches = 0;
  double end_time = 0.0;
  bool no_plots = false;
  CLI::Option *o_shapes = nullptr, *o_angles = nullptr, *o_orifices = nullptr, *o_repeats = nullptr,
              *o_count = nullptr, *o_model = nullptr, *o_set = nullptr, *o_configurations = nullptr,
              *o_avalanches = nullptr, *o_end_time = nullptr;
};

// The settings: a preset's, or those of a study.toml, with the options given on top.
// Prints what is wrong and returns empty on bad input.
std::optional<StudySettings> resolve(StudyKind kind, StudyOptions& o) {
  std::optional<StudySettings> s;
  if (!o.study_file.empty()) {
    if (!o.preset.empty()) {
      fmt::print(stderr, "error: --preset and --study: give one; the study file holds its preset's settings\n");
      return std::nullopt;
    }
    std::ifstream in(o.study_file);
    if (!in) {
      fmt::print(stderr, "error: --study {}: cannot read the file; expected a study.toml written by `sipdem study`\n",
                 o.study_file);
      return std::nullopt;
    }
    std::stringstream text;
    text << in.rdbuf();
    study::StudyFileRead r = study::parse_study_file(text.str(), o.study_file);
    if (r.errors.empty() && r.settings.kind != kind)
      r.errors.push_back(fmt::format("{}: study.kind: \"{}\"; this is `sipdem study {}`: run `sipdem study {}`",
                                     o.study_file, to_string(r.settings.kind), to_string(kind),
                                     to_string(r.settings.kind)));
    for (const std::string& e : r.errors) fmt::print(stderr, "error: {}\n", e);
    if (!r.errors.empty()) return std::nullopt;
    s = r.settings;
  } else {
    if (o.preset.empty()) o.preset = "default";
    s = study::preset_settings(kind, o.preset);
    if (!s) {
      fmt::print(stderr, "error: --preset: \"{}\" is not a preset; expected one of {}\n", o.preset,
                 fmt::join(study::preset_names(), ", "));
      return std::nullopt;
    }
  }
  // Lists: empty items are dropped, so `--shapes ""` is an empty list (refused below).
  std::erase(o.shapes, std::string());
  std::erase(o.configurations, std::string());
  // A vertices file is kept by its absolute path, so that study.toml finds it from anywhere.
  if (o.o_shapes->count()) {
    s->shapes = o.shapes;
    for (std::string& item : s->shapes)
      if (std::filesystem::path(item).extension() == ".csv")
        item = std::filesystem::absolute(item).lexically_normal().string();
  }
  if (o.o_angles->count()) s->base_angles = o.angles;
  if (o.o_orifices->count()) s->orifices = o.orifices;
  if (o.o_repeats->count()) s->repeats = o.repeats;
  if (o.o_count->count()) s->count = o.count;
  if (o.o_model->count()) s->model = o.model;
  if (o.o_set->count()) s->sets = o.sets;
  if (o.o_configurations && o.o_configurations->count()) s->configurations = o.configurations;
  if (o.o_avalanches && o.o_avalanches->count()) s->avalanches = o.avalanches;
  if (o.o_end_time && o.o_end_time->count()) s->end_time = o.end_time;
  const auto errors = study::validate(*s);
  for (const std::string& e : errors) fmt::print(stderr, "error: {}\n", e);
  if (!errors.empty()) return std::nullopt;
  return s;
}

void add_study_kind(CLI::App& parent, StudyKind kind, const char* description, int& rc) {
  auto o = std::make_shared<StudyOptions>();
  auto* app = parent.add_subcommand(to_string(kind), description);
  app->add_option("--preset", o->preset,
                  kind == StudyKind::clogging
                      ? "quick (80 particles, 3 avalanches per case), default (150, 100) or paper (150, 300, 3 seeds)"
                  : kind == StudyKind::profiles
                      ? "quick (500 particles, 2 widths, 1.5 s), default (3000, 6 widths, 5 s) or paper (5000, 10 s, 3 seeds)"
                      : "quick (CI scale, minutes), default (2000 particles) or paper (4000)");
  app->add_option("--study", o->study_file, "take the settings from a study.toml (rerun a study exactly)");
  app->add_option("--out", o->run.out_dir, "output directory (default out/study_<kind>_<preset>)");
  app->add_option("--jobs", o->run.jobs, "cases at once (default: all cores; 1 per rank under mpirun)")
      ->check(CLI::PositiveNumber);
  o->o_repeats = app->add_option("--repeats", o->repeats, "seeds per (shape, angle, orifice)");
  o->o_count = app->add_option("--count", o->count, "particles per case");
  o->o_model = app->add_option("--model", o->model,
                                kind == StudyKind::fidelity ? "refused: each configuration sets the model" : "rigid or siphpm");
  if (kind == StudyKind::fidelity)
    o->o_configurations = app->add_option("--configurations", o->configurations,
                                          "comma-separated: paper,paper-rigid,fair,spheropolygon (default all)")
                              ->delimiter(',');
  if (kind == StudyKind::clogging)
    o->o_avalanches = app->add_option("--avalanches", o->avalanches, "avalanches per case (clogging.avalanches)");
  if (kind == StudyKind::profiles)
    o->o_end_time = app->add_option("--end-time", o->end_time, "simulated seconds per case (simulation.end_time)");
  o->o_shapes = app->add_option("--shapes", o->shapes,
                                 "comma-separated: triangle,square,...,decagon,circle, cross, rectangle:<aspect "
                                 "ratio>, <vertices file>.csv")
                    ->delimiter(',');
  o->o_angles = app->add_option("--angles", o->angles,
                                 kind == StudyKind::clogging || kind == StudyKind::profiles
                                     ? "refused: the silo has a flat bottom"
                                 : kind == StudyKind::beverloo
                                     ? "comma-separated base angles, degrees; 0 is the flat-bottomed silo"
                                     : "comma-separated base angles, degrees")
                    ->delimiter(',');
  o->o_orifices = app->add_option("--orifices", o->orifices, "comma-separated orifice widths, m")->delimiter(',');
  o->o_set = app->add_option("--set", o->sets, "override a case key for every case, e.g. --set contact.friction=0.3");
  app->add_flag("--no-plots", o->no_plots, "tables only: skip the plot and report script");
  app->callback([o, kind, &rc] {
    const auto s = resolve(kind, *o);
    if (!s) {
      rc = exit_bad_input;
      return;
    }
    if (o->run.out_dir.empty()) o->run.out_dir = fmt::format("out/study_{}_{}", to_string(kind), s->preset);
    o->run.plots = !o->no_plots;
    try {
      rc = run_study(*s, o->run);
    } catch (const std::exception& e) {  // the file system failed under the study
      fmt::print(stderr, "error: {}\n", e.what());
      rc = exit_runtime;
    }
  });
}

}  // namespace

void add_study_command(CLI::App& app, int& rc) {
  auto* study = app.add_subcommand("study", "run a whole study: many cases, aggregated, plotted, reported");
  study->require_subcommand(1);
  add_study_kind(*study, StudyKind::roundness,
                 "flow rate against roundness: triangle ... decagon and circle at base angles 65, 70, 75 deg", rc);
  add_study_kind(*study, StudyKind::beverloo,
                 "circles through five orifice widths: fit of the 2D Beverloo law per base angle (0: the flat silo)", rc);
  add_study_kind(*study, StudyKind::fidelity,
                 "the roundness study under the paper's model and models without its cover's artefacts, side by side",
                 rc);
  add_study_kind(*study, StudyKind::clogging,
                 "mean avalanche size against outlet width in the refilled flat silo: exponential and power-law fits",
                 rc);
  add_study_kind(*study, StudyKind::profiles,
                 "outlet velocity profiles of discs in the refilled flat silo, collapsed as v/v0 against 2x/D", rc);
}

}  // namespace sipdem::cli
