// sipdem bench: the throughput benchmark. Runs standard hopper cases (hexagons at base
// angle 70 degrees, the default case scaled to the particle count) for a warm-up and
// then a fixed number of timed steps, and prints per case: sub-sphere-steps per second,
// ns per sub-sphere-step, contacts per step, neighbour-list rebuilds, and peak memory
// per sub-sphere (all of it, and the part above the program's own footprint at start,
// "B/subsph>0": what a sub-sphere costs, which the total approaches at large counts).
// Each case runs in a child process (the program itself, `bench --case`), so its peak
// resident memory is its own. `bench --ratio COUNT:THREADS` instead runs both models in
// one process and takes their timed slices in turn, for the siphpm / rigid ratio on a
// machine whose speed drifts; `bench --ratio-case CASE` does the same over whole runs of
// a case (bench_run_ratio.hpp).
//
// Every case starts from the default case (2000 hexagons) after `--warmup` steps of
// filling, when the charge has fallen onto the plug and the lower bed is in contact.
// Larger counts are that bed tiled side by side (count / 2000 hoppers in one world), so
// every size carries the same load per sub-sphere and the scaling with the sub-sphere
// count is measured on equal work. The timed steps are plain stepper steps (broad
// phase, contacts, the rigid or siphpm stage, integration) with the filling drag on; the
// contacts per step are printed so the load is visible.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bench_run_ratio.hpp"
#include "commands.hpp"
#include "sipdem/io/lammps_data.hpp"
#include "sipdem/physics/contact_forces.hpp"
#include "sipdem/scenario/run.hpp"

namespace sipdem::cli {

namespace {

struct BenchCase {
  Model model;
  int count;
  int threads;
};


// A field of /proc/self/status in bytes: VmHWM (peak resident) or VmRSS (resident now).
double status_bytes(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field + ":", 0) == 0) return 1024.0 * std::stod(line.substr(field.size() + 1));  // kB
  return 0.0;
}

// The benchmark bed of one model: the default case after `warmup` filling steps, tiled
// side by side to `count` particles, prepared for timed steps.
RunState make_bed(Model model, int count, int warmup, ResolvedCase& c) {
  HopperCase def;
  def.subspheres.model = model;
  c = resolve(def);
  RunState st = start_run(c);
  advance_run(st, c, {}, warmup);
  World& w = st.world;
  const double pitch = 1.1 * c.def.hopper.width;
  const int copies = std::max(1, (count + c.def.particles.count - 1) / c.def.particles.count);
  if (copies > 1) {
    const World base = w;
    for (int k = 1; k < copies; ++k) append_shifted_copy(w, base, {k * pitch, 0.0});
  }
  st.stepper.neighbor.hi.x += (copies - 1) * pitch;
  prepare(w, st.stepper);
  return st;
}

// Wall seconds of n steps.
double timed_steps(RunState& st, int n) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) step(st.world, st.stepper);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The child: one case, one JSON line on stdout.
int run_one(const std::string& spec, int warmup, int steps) {
  BenchCase b{};
  char model[16] = {};
  if (std::sscanf(spec.c_str(), "%15[a-z]:%d:%d", model, &b.count, &b.threads) != 3 ||
      (std::string(model) != "rigid" && std::string(model) != "siphpm") || b.count < 1 || b.threads < 1) {
    fmt::print(stderr, "error: --case {}: expected MODEL:COUNT:THREADS, e.g. rigid:2000:1\n", spec);
    return exit_bad_input;
  }
  b.model = std::string(model) == "siphpm" ? Model::siphpm : Model::rigid;
  // The program itself (code, libraries, the OpenMP runtime) before any world exists:
  // what a sub-sphere costs is the peak above this, which is what large counts approach.
  const double start_bytes = status_bytes("VmRSS");
  omp_set_num_threads(b.threads);
  ResolvedCase c;
  RunState st = make_bed(b.model, b.count, warmup, c);
  World& w = st.world;
  Stepper& s = st.stepper;
  const int64_t builds0 = s.list.builds;
  // Ten timed slices; the contact count is sampled between them, outside the timing.
  int64_t contacts = 0;
  const int samples = 10;
  double wall = 0.0;
  for (int k = 0; k < samples; ++k) {
    wall += timed_steps(st, steps / samples);
    contacts += s.contacts.contacts;
  }
  const double peak_bytes = status_bytes("VmHWM");
  const double sub_steps = static_cast<double>(w.subs.size()) * (steps / samples * samples);
  nlohmann::json j = {{"case", spec},
                      {"particles", w.hosts.size()},
                      {"subspheres", w.subs.size()},
                      {"steps", steps / samples * samples},
                      {"wall_seconds", wall},
                      {"subsphere_steps_per_second", sub_steps / wall},
                      {"ns_per_subsphere_step", 1e9 * wall / sub_steps},
                      {"contacts_per_step", static_cast<double>(contacts) / samples},
                      {"neighbor_rebuilds", s.list.builds - builds0},
                      {"listed_pairs_per_subsphere", static_cast<double>(s.list.pair_count()) / w.subs.size()},
                      {"peak_bytes_per_subsphere", peak_bytes / w.subs.size()},
                      {"peak_bytes_per_subsphere_above_start", (peak_bytes - start_bytes) / w.subs.size()},
                      {"dt", c.dt}};
  fmt::print("{}\n", j.dump());
  return exit_ok;
}

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::stoi(item));
  return v;
}

// A child running `bench --case spec`, its JSON line read by result().
class BenchChild {
 public:
  BenchChild(const std::filesystem::path& self, const std::string& spec, int warmup, int steps)
      : spec_(spec),
        pipe_(popen(fmt::format("'{}' bench --case {} --warmup {} --steps {}", self.string(), spec, warmup, steps).c_str(),
                    "r"),
              pclose) {}
  // Waits for the child; nothing if it failed.
  std::optional<nlohmann::json> result() {
    std::string out;
    char buf[4096];
    while (pipe_ && std::fgets(buf, sizeof buf, pipe_.get())) out += buf;
    try {
      return nlohmann::json::parse(out);
    } catch (const nlohmann::json::exception&) {
      fmt::print(stderr, "error: bench case {} failed\n", spec_);
      return std::nullopt;
    }
  }

 private:
  std::string spec_;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe_;
};

int run_all(const std::vector<int>& counts, const std::vector<int>& threads, const std::vector<std::string>& models,
            int warmup, int steps) {
  fmt::print("sipdem bench: hexagons, base angle 70 deg; the bed after {} filling steps, tiled to the count; {} "
             "timed steps per case\n",
             warmup, steps);
  fmt::print("{:<8} {:>7} {:>8} {:>7} {:>14} {:>10} {:>12} {:>9} {:>12} {:>12}\n", "model", "count", "subsph",
             "threads", "subsph-steps/s", "ns/subst", "contacts/st", "rebuilds", "peak B/subsph", "B/subsph>0");
  std::vector<nlohmann::json> rows;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");  // not the shell's
  for (const std::string& m : models)
    for (int n : counts)
      for (int t : threads) {
        const std::optional<nlohmann::json> result = BenchChild(self, fmt::format("{}:{}:{}", m, n, t), warmup, steps).result();
        if (!result) return exit_runtime;
        const nlohmann::json& j = *result;
        fmt::print("{:<8} {:>7} {:>8} {:>7} {:>14.4g} {:>10.2f} {:>12.0f} {:>9} {:>13.0f} {:>12.0f}\n", m, n,
                   j["subspheres"].get<int64_t>(), t, j["subsphere_steps_per_second"].get<double>(),
                   j["ns_per_subsphere_step"].get<double>(), j["contacts_per_step"].get<double>(),
                   j["neighbor_rebuilds"].get<int64_t>(), j["peak_bytes_per_subsphere"].get<double>(),
                   j["peak_bytes_per_subsphere_above_start"].get<double>());
        rows.push_back(j);
      }
  // Ratios the targets are stated in: two threads over one, siphpm over rigid.
  auto find = [&](const std::string& spec) -> const nlohmann::json* {
    for (const auto& r : rows)
      if (r["case"] == spec) return &r;
    return nullptr;
  };
  // The machine's ceiling for two threads: two one-thread runs at once, their summed
  // throughput over that of one alone (shared caches, memory bandwidth, cores that are
  // hyperthreads of one); the two-thread speed-up as a share of it.
  const auto throughput = [](const nlohmann::json& j) { return j["subsphere_steps_per_second"].get<double>(); };
  for (const std::string& m : models)
    for (int n : counts)
      if (const auto *a = find(fmt::format("{}:{}:1", m, n)), *b = find(fmt::format("{}:{}:2", m, n)); a && b) {
        const std::string spec = fmt::format("{}:{}:1", m, n);
        BenchChild first(self, spec, warmup, steps), second(self, spec, warmup, steps);
        const std::optional<nlohmann::json> x = first.result(), y = second.result();
        if (!x || !y) return exit_runtime;
        const double speed_up = throughput(*b) / throughput(*a);
        const double ceiling = (throughput(*x) + throughput(*y)) / throughput(*a);
        fmt::print("{} {}: 2 threads / 1 thread {:.2f}; two 1-thread runs at once {:.2f} x the throughput of one "
                   "alone; the threads reach {:.0f} % of that\n",
                   m, n, speed_up, ceiling, 100.0 * speed_up / ceiling);
      }
  for (int n : counts)
    for (int t : threads)
      if (const auto *r = find(fmt::format("rigid:{}:{}", n, t)), *s = find(fmt::format("siphpm:{}:{}", n, t)); r && s)
        fmt::print("wall time per simulated second, siphpm / rigid, {} particles, {} thread(s): {:.2f}\n", n, t,
                   ((*s)["wall_seconds"].get<double>() / ((*s)["steps"].get<double>() * (*s)["dt"].get<double>())) /
                       ((*r)["wall_seconds"].get<double>() / ((*r)["steps"].get<double>() * (*r)["dt"].get<double>())));
  return exit_ok;
}

// The table of cases: --counts and --threads as comma-separated lists.
int run_table(const std::string& counts, const std::string& threads, const std::vector<std::string>& models,
              int warmup, int steps) {
  std::vector<int> n, t;
  try {
    n = parse_list(counts);
    t = parse_list(threads);
  } catch (const std::exception&) {
    fmt::print(stderr, "error: --counts and --threads take comma-separated whole numbers, e.g. --counts 2000,8000\n");
    return exit_bad_input;
  }
  return run_all(n, t, models, warmup, steps);
}

// Both models in one process, their timed slices taken in turn (rigid, siphpm, then
// siphpm, rigid, ...), so a busy spell of the machine falls on both alike: the wall time
// per simulated second, siphpm / rigid, as the median of the slices' ratios.
int run_ratio(const std::string& spec, int warmup, int steps) {
  int count = 0, threads = 0;
  char rest = 0;
  if (std::sscanf(spec.c_str(), "%d:%d%c", &count, &threads, &rest) != 2 || count < 1 || threads < 1) {
    fmt::print(stderr, "error: --ratio {}: expected COUNT:THREADS, e.g. 2000:1\n", spec);
    return exit_bad_input;
  }
  omp_set_num_threads(threads);
  ResolvedCase cr, cs;
  RunState rigid = make_bed(Model::rigid, count, warmup, cr);
  RunState siphpm = make_bed(Model::siphpm, count, warmup, cs);
  const int slices = 10, n = steps / slices;
  std::vector<double> ratios;
  double wall_r = 0.0, wall_s = 0.0;
  for (int k = 0; k < slices; ++k) {
    const bool rigid_first = k % 2 == 0;
    double t_r = 0.0, t_s = 0.0;
    (rigid_first ? t_r : t_s) = timed_steps(rigid_first ? rigid : siphpm, n);
    (rigid_first ? t_s : t_r) = timed_steps(rigid_first ? siphpm : rigid, n);
    ratios.push_back((t_s / cs.dt) / (t_r / cr.dt));
    wall_r += t_r;
    wall_s += t_s;
  }
  std::sort(ratios.begin(), ratios.end());
  const auto ns_per_subsphere_step = [&](double wall, const RunState& st) {
    return 1e9 * wall / (static_cast<double>(st.world.subs.size()) * n * slices);
  };
  fmt::print("wall time per simulated second, siphpm / rigid, {} particles, {} thread(s), slices in turn: median {:.2f} "
             "(slices {:.2f}-{:.2f}; all slices {:.2f}); {} steps each after {} filling steps, {:.2f} ns per "
             "sub-sphere-step rigid, {:.2f} siphpm\n",
             rigid.world.hosts.size(), threads, median(ratios), ratios.front(), ratios.back(),
             (wall_s / cs.dt) / (wall_r / cr.dt), n * slices, warmup, ns_per_subsphere_step(wall_r, rigid),
             ns_per_subsphere_step(wall_s, siphpm));
  return exit_ok;
}

}  // namespace

void add_bench_command(CLI::App& app, int& rc) {
  struct Options {
    std::string counts = "2000,8000,32000", threads = "1,2", one_case, ratio, ratio_case, lammps_data;
    std::string compare = "model";
    std::vector<std::string> models = {"rigid", "siphpm"}, sets, against;
    int warmup = 16000, steps = 1000, slice = 2000;
  };
  auto o = std::make_shared<Options>();
  auto* bench = app.add_subcommand("bench", "throughput benchmark of standard hopper cases");
  bench->add_option("--counts", o->counts, "particle counts, comma separated (rounded up to copies of 2000)")->capture_default_str();
  bench->add_option("--threads", o->threads, "thread counts, comma separated")->capture_default_str();
  bench->add_option("--models", o->models, "models, comma separated")->delimiter(',')->check(CLI::IsMember({"rigid", "siphpm"}))->capture_default_str();
  bench->add_option("--warmup", o->warmup, "untimed filling steps of the 2000-hexagon bed first")->check(CLI::NonNegativeNumber)->capture_default_str();
  bench->add_option("--steps", o->steps, "timed steps, in ten timed slices (so at least 10)")
      ->check(CLI::Range(10, 1000000000))
      ->capture_default_str();
  auto* one_case = bench->add_option("--case", o->one_case, "run one case MODEL:COUNT:THREADS and print it as JSON");
  bench->add_option("--ratio", o->ratio,
                    "time rigid and siphpm at COUNT:THREADS in one process, their slices in turn, and print the "
                    "median ratio of wall time per simulated second (steadier on a busy machine)")
      ->excludes(one_case);
  auto* ratio_case =
      bench->add_option("--ratio-case", o->ratio_case,
                        "run CASE (a case file) to its end twice in one process, as --compare says (default: rigid "
                        "and siphpm), their slices in turn, and print the ratio of wall time per simulated second, "
                        "whole runs and by phase (threads: the case's simulation.threads)")
          ->excludes(one_case)
          ->excludes("--ratio");
  bench->add_option("--set", o->sets, "with --ratio-case: override a case key, e.g. --set particles.count=500")
      ->needs(ratio_case);
  auto* compare =
      bench->add_option("--compare", o->compare,
                        "with --ratio-case: what the two runs differ in: model (rigid, siphpm), representation (rigid "
                        "sub-spheres, spheropolygon) or threads (1, simulation.threads or all cores)")
          ->check(CLI::IsMember({"model", "representation", "threads"}))
          ->needs(ratio_case)
          ->capture_default_str();
  bench->add_option("--against", o->against,
                    "with --ratio-case: compare the case with itself plus this override of a case key, e.g. "
                    "--against simulation.skin=5e-4 (repeatable; in place of --compare)")
      ->needs(ratio_case)
      ->excludes(compare);
  bench->add_option("--slice", o->slice, "with --ratio-case: steps per timed slice")
      ->check(CLI::Range(1, 1000000000))
      ->needs(ratio_case)
      ->capture_default_str();
  bench->add_option("--lammps-data", o->lammps_data,
                    "write the rigid 2000-hexagon case after --warmup steps as LAMMPS input files (bench/peers/lammps/)");
  bench->callback([o, &rc] {
    // one mode per call, first match wins (--case, --ratio and --ratio-case exclude each other)
    if (!o->lammps_data.empty()) rc = lammps_bench_export(o->lammps_data, o->warmup, o->steps);
    else if (!o->one_case.empty()) rc = run_one(o->one_case, o->warmup, o->steps);
    else if (!o->ratio.empty()) rc = run_ratio(o->ratio, o->warmup, o->steps);
    else if (!o->ratio_case.empty()) rc = run_ratio_case(o->ratio_case, o->sets, o->slice,
                          !o->against.empty()            ? Compared::overrides
                          : o->compare == "representation" ? Compared::representation
                          : o->compare == "threads"      ? Compared::threads
                                                         : Compared::model,
                          o->against);
    else rc = run_table(o->counts, o->threads, o->models, o->warmup, o->steps);
  });
}

}  // namespace sipdem::cli
