#include "study_driver.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "sipdem/io/output_files.hpp"
#include "sipdem/io/svg_plot.hpp"
#include "sipdem/study/beverloo_summary.hpp"
#include "sipdem/study/clogging_study.hpp"
#include "sipdem/study/fidelity.hpp"
#include "sipdem/study/profiles_study.hpp"
#include "sipdem/study/study_progress.hpp"
#include "sipdem/study/study_results.hpp"
#include "stop_signals.hpp"
#include "study_processes.hpp"
#include "study_ranks.hpp"

namespace sipdem::cli {

namespace fs = std::filesystem;
using namespace sipdem::study;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A case is finished when its summary.json is complete: run writes it last, atomically.
bool case_finished(const fs::path& case_dir) {
  if (!fs::exists(case_dir / "summary.json") || !fs::exists(case_dir / "series.csv")) return false;
  const auto j = nlohmann::json::parse(read_text(case_dir / "summary.json"), nullptr, false);
  return !j.is_discarded() && summary_is_complete(j);
}

// A probe is finished when its JSON parses: the driver moves it into place once the probe
// has exited 0.
std::optional<nlohmann::json> probe_result(const fs::path& json) {
  if (!fs::exists(json)) return std::nullopt;
  auto j = nlohmann::json::parse(read_text(json), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("face_restitution")) return std::nullopt;
  return j;
}

std::vector<std::string> with_sets(std::vector<std::string> argv, const std::vector<std::string>& sets) {
  for (const std::string& s : sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  return argv;
}

std::vector<std::string> run_argv(const fs::path& dir, const StudyCase& c) {
  // /proc/self/exe, resolved by the child as it starts, is this very program even if the
  // file was rebuilt meanwhile: every case of a study runs the same code. One thread per
  // case: cases run side by side, and results do not depend on the count.
  return with_sets({"/proc/self/exe", "run", (dir / "base_case.toml").string(), "--out", (dir / "cases" / c.name).string(),
                    "--threads", "1"},
                   c.sets);
}

// The plot script: $SIPDEM_STUDY_PLOTS, else installed beside the program
// (<prefix>/share/sipdem), else in a source tree holding the build directory, else the
// source tree this program was built from.
fs::path plot_script(const fs::path& exe) {
  if (const char* env = std::getenv("SIPDEM_STUDY_PLOTS")) return env;
  const fs::path bin = exe.parent_path();
  for (const fs::path& p : {bin / "../share/sipdem/study_plots.py", bin / "../scripts/study_plots.py"})
    if (fs::exists(p)) return fs::weakly_canonical(p);
  return fs::path(SIPDEM_SOURCE_DIR) / "scripts/study_plots.py";
}

// The Python with matplotlib: $SIPDEM_PYTHON, else the one found at configure time
// (Debian's /usr/bin/python3, which python3-matplotlib serves).
std::string python() {
  const char* env = std::getenv("SIPDEM_PYTHON");
  return env ? env : SIPDEM_PYTHON;
}

std::string cases_csv(const std::vector<StudyCase>& cases, const std::vector<bool>& finished, const fs::path& dir) {
  std::string out = "name,configuration,shape,sides,base_angle,orifice,seed,status,dir\n";
  for (size_t i = 0; i < cases.size(); ++i) {
    const StudyCase& c = cases[i];
    out += fmt::format("{},{},{},{},{:g},{:g},{},{},{}\n", c.name, c.configuration, c.shape, study::sides_cell(c.sides), c.base_angle,
                       c.orifice, c.seed,
                       finished[i] ? "finished" : "failed", (dir / "cases" / c.name).string());
  }
  return out;
}

// Every case and probe must load as a case file before anything runs: a bad --set is bad
// input. One of a fidelity configuration that does not load names its configuration; one of
// a rectangle or a vertices file, its shape.
bool case_loads(const std::string& name, const std::string& configuration, const std::string& shape, int sides,
                const std::vector<std::string>& sets, bool print) {
  const LoadedCase lc = parse_case(base_case_text(), "study case " + name, sets);
  if (lc.ok()) return true;
  if (print) {
    report_errors(lc);
    if (!configuration.empty())
      fmt::print(stderr,
                 "error: --configurations: the cases of configuration {} do not load with this sipdem (its keys: "
                 "{}); leave it out of --configurations\n",
                 configuration, fmt::join(find_configuration(configuration)->sets, ", "));
    else if (sides == study::not_regular)
      fmt::print(stderr, "error: --shapes: the cases of shape {} do not load; fix it or leave it out of --shapes\n",
                 shape);
  }
  return false;
}

bool study_loads(const std::vector<StudyCase>& cases, const std::vector<StudyProbe>& probes, bool print) {
  for (const StudyCase& c : cases)
    if (!case_loads(c.name, c.configuration, c.shape, c.sides, c.sets, print)) return false;
  for (const StudyProbe& p : probes)
    if (!case_loads("probe " + p.name, p.configuration, p.shape, p.sides, p.sets, print)) return false;
  return true;
}

// The probes' figures, of those that finished.
ProbeTable read_probes(const std::vector<StudyProbe>& probes, const fs::path& dir) {
  ProbeTable out;
  for (const StudyProbe& p : probes)
    if (const auto j = probe_result(dir / "probe" / (p.name + ".json"))) out[p.name] = probe_figures(*j);
  return out;
}

// Which cases finished, with cases.csv written for them.
std::vector<bool> finished_cases(const std::vector<StudyCase>& cases, const fs::path& dir) {
  std::vector<bool> finished(cases.size(), false);
  for (size_t i = 0; i < cases.size(); ++i) finished[i] = case_finished(dir / "cases" / cases[i].name);
  write_file_atomically((dir / "cases.csv").string(), cases_csv(cases, finished, dir));
  return finished;
}

// read(case, its summary.json, the text of its `table`) of each finished case, in order.
template <class F>
auto read_finished(const std::vector<StudyCase>& cases, const fs::path& dir, const char* table, F read) {
  std::vector<decltype(read(cases[0], nlohmann::json(), std::string()))> out;
  const std::vector<bool> finished = finished_cases(cases, dir);
  for (size_t i = 0; i < cases.size(); ++i) {
    const fs::path cd = dir / "cases" / cases[i].name;
    if (finished[i])
      out.push_back(read(cases[i], nlohmann::json::parse(read_text(cd / "summary.json")), read_text(cd / table)));
  }
  return out;
}

// The clogging study's aggregates: clogging.csv, clogging.json, clogging.svg and summary.md.
int aggregate_clogging_study(const StudySettings& s, const std::vector<StudyCase>& cases, const fs::path& dir) {
  const std::vector<CloggingCase> results =
      read_finished(cases, dir, "avalanches.csv", [](const StudyCase& c, const nlohmann::json& j, const std::string& t) {
        return clogging_case(c.shape, c.sides, c.orifice, c.seed, j, t);
      });
  const auto rows = aggregate_clogging(results);
  write_file_atomically((dir / "clogging.csv").string(), clogging_csv(results, rows));
  write_file_atomically((dir / "clogging.json").string(), clogging_fits_json(rows).dump(2) + "\n");
  write_file_atomically((dir / "clogging.svg").string(), svg_plot(clogging_plot(rows)));
  const std::string md =
      fmt::format("# sipdem study clogging: preset {}, {} particles, model {}, {} avalanches per case\n\n{}", s.preset,
                  s.count, s.model, s.avalanches, clogging_markdown(rows));
  write_file_atomically((dir / "summary.md").string(), md);
  fmt::print("\n{}\n", md);
  return static_cast<int>(results.size());
}

// The profiles study's aggregates: profiles.csv, profiles.json, profiles.svg,
// profiles_v0.svg and summary.md.
int aggregate_profiles_study(const StudySettings& s, const std::vector<StudyCase>& cases, const fs::path& dir) {
  const std::vector<ProfileCase> results = read_finished(
      cases, dir, "outlet_profile.csv", [](const StudyCase& c, const nlohmann::json& j, const std::string& t) {
        return profile_case(c.shape, c.orifice, c.seed, j, t);
      });
  write_file_atomically((dir / "profiles.csv").string(), profiles_csv(results));
  write_file_atomically((dir / "profiles.json").string(), profiles_json(results).dump(2) + "\n");
  write_file_atomically((dir / "profiles.svg").string(), svg_plot(collapsed_profiles_plot(results)));
  write_file_atomically((dir / "profiles_v0.svg").string(), svg_plot(centre_speed_plot(results)));
  const std::string md =
      fmt::format("# sipdem study profiles: preset {}, {} particles, model {}, refilled flat silo, {:g} s per case\n\n{}",
                  s.preset, s.count, s.model, s.end_time, profiles_markdown(results));
  write_file_atomically((dir / "summary.md").string(), md);
  fmt::print("\n{}\n", md);
  return static_cast<int>(results.size());
}

// Writes the aggregates of the finished cases; returns how many there were.
int aggregate_study(const StudySettings& s, const std::vector<StudyCase>& cases, const fs::path& dir) {
  if (s.kind == StudyKind::clogging) return aggregate_clogging_study(s, cases, dir);
  if (s.kind == StudyKind::profiles) return aggregate_profiles_study(s, cases, dir);
  const std::vector<CaseResult> results =
      read_finished(cases, dir, "series.csv", [](const StudyCase& c, const nlohmann::json& j, const std::string& t) {
        return case_result(c.configuration, c.shape, j, t);
      });
  const auto rows = aggregate(results);
  std::string md;
  if (s.kind == StudyKind::fidelity) {
    const ProbeTable probes = read_probes(study_probes(s), dir);
    write_file_atomically((dir / "summary.csv").string(), fidelity_summary_csv(rows, probes));
    md = fmt::format("# sipdem study fidelity: preset {}, {} particles, configurations {}\n\n{}", s.preset, s.count,
                     fmt::join(s.configurations, ", "), fidelity_summary_markdown(rows, probes, s.configurations));
    write_file_atomically((dir / "fidelity.json").string(),
                          to_json(fidelity_findings(rows, s.configurations)).dump(2) + "\n");
  } else {
    write_file_atomically((dir / "summary.csv").string(), summary_csv(rows));
    const bool flat_beverloo = s.kind == StudyKind::beverloo &&
                               std::find(s.base_angles.begin(), s.base_angles.end(), 0.0) != s.base_angles.end();
    const std::string count =
        flat_beverloo ? fmt::format("{} particles ({} in the flat silo)", s.count, beverloo_flat_silo_count(s.orifices, s.count))
                      : fmt::format("{} particles", s.count);
    md = fmt::format("# sipdem study {}: preset {}, {}, model {}\n\n{}", to_string(s.kind), s.preset, count, s.model,
                     summary_markdown(rows));
    write_file_atomically((dir / "beverloo.json").string(), beverloo_summary(rows).dump(2) + "\n");
  }
  write_file_atomically((dir / "summary.md").string(), md);
  fmt::print("\n{}\n", md);
  return static_cast<int>(results.size());
}

}  // namespace

int run_study(const StudySettings& s, const StudyRunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  StudyRanks ranks;
  const bool root = ranks.root();
  if (ranks.mpirun_without_mpi()) {
    if (root) fmt::print(stderr, "error: started by mpirun, but this sipdem was built without MPI: rebuild with "
                                 "libopenmpi-dev installed, or run the study without mpirun (--jobs N)\n");
    return exit_bad_input;
  }
  const fs::path dir = o.out_dir;
  const std::vector<StudyCase> cases = study_cases(s);
  const std::vector<StudyProbe> probes = study_probes(s);
  if (!study_loads(cases, probes, root)) return exit_bad_input;
  const std::string settings = study_file_text(s);
  if (fs::exists(dir / "study.toml") && read_text(dir / "study.toml") != settings) {
    if (root)
      fmt::print(stderr,
                 "error: --out {}: holds a study with other settings ({}); expected the same settings to resume it: "
                 "rerun it with --study {} --out {}, or choose another --out\n",
                 dir.string(), (dir / "study.toml").string(), (dir / "study.toml").string(), dir.string());
    return exit_bad_input;
  }
  ranks.barrier();  // every rank has read study.toml before rank 0 writes it
  int setup_failed = 0;
  if (root) {
    try {
      make_output_dir((dir / "cases").string());
      make_output_dir((dir / "logs").string());
      write_file_atomically((dir / "study.toml").string(), settings);
      write_file_atomically((dir / "base_case.toml").string(), base_case_text());
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      setup_failed = 1;
    }
  }
  if (ranks.max(setup_failed)) return exit_runtime;

  // Ranks may share a machine: without --jobs, each runs one case at a time.
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int parallel = o.jobs > 0 ? o.jobs : ranks.size() > 1 ? 1 : cores;
  // The probes (the longest jobs, so first) and the cases, dealt out round robin: rank r
  // runs jobs r, r + K, r + 2K, ...
  struct Unit {
    std::string name;  // as printed: a case's name, or probe/<configuration>/<shape>
    ChildJob job;
    fs::path part, result;  // a probe's JSON as it is written and once it is complete
    StudyJobKind kind;
  };
  std::vector<Unit> units;
  for (const StudyProbe& p : probes) {
    const fs::path json = dir / "probe" / (p.name + ".json");
    units.push_back({"probe/" + p.name,
                     {with_sets({"/proc/self/exe", "probe", (dir / "base_case.toml").string()}, p.sets),
                      (dir / "logs" / "probe" / (p.name + ".log")).string(), json.string() + ".part"},
                     json.string() + ".part",
                     json,
                     {"probe", p.configuration, p.shape}});
  }
  for (const StudyCase& c : cases)
    units.push_back({c.name,
                     {run_argv(dir, c), (dir / "logs" / (c.name + ".log")).string(), ""},
                     {},
                     {},
                     {"case", c.configuration, c.shape}});
  const auto finished = [&](const Unit& u) {
    return u.result.empty() ? case_finished(dir / "cases" / u.name) : probe_result(u.result).has_value();
  };
  std::vector<const Unit*> mine;
  std::vector<ChildJob> jobs;
  int skipped = 0, skipped_probes = 0;
  for (size_t i = static_cast<size_t>(ranks.rank()); i < units.size(); i += static_cast<size_t>(ranks.size())) {
    const Unit& u = units[i];
    if (finished(u)) {
      ++(u.result.empty() ? skipped : skipped_probes);
      continue;
    }
    if (u.result.empty()) fs::remove_all(dir / "cases" / u.name);  // a killed case starts again from a fresh directory
    fs::create_directories(fs::path(u.job.log).parent_path());
    if (!u.part.empty()) fs::create_directories(u.part.parent_path());
    mine.push_back(&u);
    jobs.push_back(u.job);
  }
  const int total_skipped = ranks.sum(skipped), total_skipped_probes = ranks.sum(skipped_probes);
  if (root)
    fmt::print("sipdem study {} (preset {}): {} cases{} into {}, {} already finished, {} to run, {} at a time{}\n",
               to_string(s.kind), s.preset, cases.size(),
               probes.empty() ? "" : fmt::format(" and {} probes", probes.size()), dir.string(),
               total_skipped + total_skipped_probes, static_cast<int>(units.size()) - total_skipped - total_skipped_probes,
               parallel * ranks.size(),
               ranks.size() > 1 ? fmt::format(" ({} MPI ranks x --jobs {})", ranks.size(), parallel) : "");
  const std::string who = ranks.size() > 1 ? fmt::format("rank {}: ", ranks.rank()) : "";
  std::vector<std::string> names;
  std::vector<StudyJobKind> kinds;
  for (const Unit* u : mine) {
    names.push_back(u->name);
    kinds.push_back(u->kind);
  }
  StudyProgress progress(names, kinds, parallel);
  const auto now = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  // On a terminal the status is one line redrawn in place, at most twice a second; in a
  // log it follows each finished job's line.
  const bool tty = isatty(fileno(stdout)) != 0;
  double drawn_at = -1.0;
  const auto draw_status = [&] {
    fmt::print("\r\033[K  {}{}", who, progress.status(now()));
    std::fflush(stdout);
    drawn_at = now();
  };
  int done = 0;
  install_stop_handlers();
  ChildEvents events;
  events.started = [&](size_t i) {
    progress.started(i, now());
    if (tty) draw_status();
  };
  events.done = [&](size_t i, int code) {
    ++done;
    progress.finished(i, now());
    if (code == 0 && !mine[i]->part.empty()) fs::rename(mine[i]->part, mine[i]->result);
    if (tty) fmt::print("\r\033[K");
    if (code == 0)
      fmt::print("  {}[{}/{}] {} finished in {}", who, done, jobs.size(), mine[i]->name,
                 format_duration(progress.duration(i)));
    else
      fmt::print("  {}[{}/{}] {} FAILED (exit {}), see {}", who, done, jobs.size(), mine[i]->name, code,
                 jobs[i].log);
    if (tty) {
      fmt::print("\n");
      draw_status();
    } else {
      fmt::print("; {}\n", progress.status(now()));
    }
  };
  events.stop = stop_signal;
  events.tick = [&] {
    if (tty && now() - drawn_at >= 0.5) draw_status();
  };
  const auto codes = run_children(jobs, parallel, events);
  if (tty && !jobs.empty()) fmt::print("\r\033[K");
  int my_failed = 0, my_failed_probes = 0;
  for (size_t i = 0; i < codes.size(); ++i)
    if (codes[i] != 0) ++(mine[i]->result.empty() ? my_failed : my_failed_probes);
  const int failed = ranks.sum(my_failed);  // also waits for every rank's jobs
  const int failed_probes = ranks.sum(my_failed_probes);
  if (const int sig = ranks.max(stop_signal())) {
    if (root)
      fmt::print(stderr, "stopped by signal {}: the finished cases are kept; run the same command again to run "
                         "the rest\n", sig);
    return exit_code_for_signal(sig);
  }
  if (!root) return failed || failed_probes ? exit_runtime : exit_ok;

  int rc = failed || failed_probes ? exit_runtime : exit_ok;
  try {
    if (aggregate_study(s, cases, dir) == 0) {
      fmt::print(stderr, "error: no case finished; see the logs in {}\n", (dir / "logs").string());
      return exit_runtime;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const nlohmann::json run{{"wall_seconds", wall},
                             {"cases", cases.size()},
                             {"cases_run", static_cast<int>(cases.size()) - total_skipped},
                             {"cases_skipped", total_skipped},
                             {"cases_failed", failed},
                             {"probes", probes.size()},
                             {"probes_run", static_cast<int>(probes.size()) - total_skipped_probes},
                             {"probes_failed", failed_probes},
                             {"jobs", parallel},
                             {"ranks", ranks.size()}};
    write_file_atomically((dir / "study_run.json").string(), run.dump(2) + "\n");
    // The clogging and profiles studies draw their plots themselves, with the tables.
    if (o.plots && s.kind != StudyKind::clogging && s.kind != StudyKind::profiles) {
      const fs::path script = plot_script(fs::read_symlink("/proc/self/exe"));
      const int plot_rc = run_child({{python(), script.string(), to_string(s.kind), dir.string()}, "", ""});
      if (plot_rc != 0) {
        fmt::print(stderr,
                   "error: the plot script {} failed (exit {}); the tables are written. It needs python3 with "
                   "matplotlib and numpy (scripts/install-deps.sh); set SIPDEM_PYTHON to choose the interpreter\n",
                   script.string(), plot_rc);
        rc = exit_runtime;
      }
    }
    fmt::print("study done in {:.1f} s: {} cases, {} run now, {} failed{}; results in {}\n",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), cases.size(),
               static_cast<int>(cases.size()) - total_skipped, failed,
               probes.empty() ? "" : fmt::format("; {} probes, {} failed", probes.size(), failed_probes), dir.string());
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_runtime;
  }
  return rc;
}

}  // namespace sipdem::cli
