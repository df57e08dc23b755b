#include "sipdem/study/study_plan.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "sipdem/world/gravity.hpp"

namespace sipdem::study {

std::string to_string(StudyKind k) {
  return k == StudyKind::roundness  ? "roundness"
         : k == StudyKind::beverloo ? "beverloo"
         : k == StudyKind::fidelity ? "fidelity"
         : k == StudyKind::clogging ? "clogging"
                                    : "profiles";
}

// The configurations of the fidelity study. paper and paper-rigid are the paper's cover
// (on the border, so the envelope exceeds A; a dashpot per sub-sphere pair, so a face
// dissipates more than a corner); fair sizes the envelope to A, covers circles like
// polygons and damps per host pair; spheropolygon drops the bumps of the cover.
const std::vector<StudyConfiguration>& fidelity_configurations() {
  static const std::vector<StudyConfiguration> configurations{
      {"paper", "nothing: the paper's model",
       {"subspheres.model=\"siphpm\"", "subspheres.placement=\"on_border\"", "contact.damping=\"per_subsphere_pair\""}},
      {"paper-rigid", "the siphpm skin (restoring springs): rigid covers",
       {"subspheres.model=\"rigid\"", "subspheres.placement=\"on_border\"", "contact.damping=\"per_subsphere_pair\""}},
      {"fair",
       "the size and damping artefacts: envelope area = A (equal_area), circles covered by a ring, one restitution "
       "per host pair",
       {"subspheres.model=\"rigid\"", "subspheres.placement=\"equal_area\"", "subspheres.circle=\"ring\"",
        "contact.damping=\"per_host_pair\""}},
      {"spheropolygon", "the bumps of the cover (interlocking of faces): smooth rounded polygons of area A",
       {"particles.representation=\"spheropolygon\"", "contact.damping=\"per_host_pair\""}}};
  return configurations;
}

std::optional<StudyConfiguration> find_configuration(std::string_view name) {
  for (const StudyConfiguration& c : fidelity_configurations())
    if (c.name == name) return c;
  return std::nullopt;
}

namespace {

StudyShape regular_shape(const std::string& name, int sides) {
  if (sides == 0) return {name, 0, {"particles.shape=\"circle\""}};
  return {name, sides, {"particles.shape=\"polygon\"", fmt::format("particles.sides={}", sides)}};
}

// "rectangle:<A>", A >= 1 (long side over short side).
std::optional<StudyShape> rectangle_shape(std::string_view item) {
  constexpr std::string_view prefix = "rectangle:";
  if (!item.starts_with(prefix)) return std::nullopt;
  const std::string text(item.substr(prefix.size()));
  double a = 0.0;
  size_t used = 0;
  try {
    a = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(a) || a < 1.0) return std::nullopt;
  return StudyShape{fmt::format("rectangle:{:g}", a), not_regular,
                    {"particles.shape=\"rectangle\"", fmt::format("particles.aspect_ratio={:.17g}", a)}};
}

// The plus sign of examples/hopper_cross.toml: two 3:1 bars crossing at their centres.
StudyShape cross_shape() {
  return {"cross", not_regular,
          {"particles.shape=\"vertices\"",
           "particles.vertices=[[0.5,-1.5],[0.5,-0.5],[1.5,-0.5],[1.5,0.5],[0.5,0.5],[0.5,1.5],[-0.5,1.5],[-0.5,0.5],"
           "[-1.5,0.5],[-1.5,-0.5],[-0.5,-0.5],[-0.5,-1.5]]"}};
}

// A vertices file, "*.csv"; a path with a quote or backslash would not survive as a TOML string.
std::optional<StudyShape> outline_shape(std::string_view item) {
  const std::filesystem::path path(item);
  if (path.extension() != ".csv" || path.stem().empty() || item.find_first_of("\"\\") != std::string_view::npos)
    return std::nullopt;
  return StudyShape{path.stem().string(), not_regular,
                    {"particles.shape=\"vertices\"", fmt::format("particles.vertices_file=\"{}\"", item)}};
}

}  // namespace

std::string sides_cell(int sides) { return sides == not_regular ? std::string() : std::to_string(sides); }

const std::vector<StudyShape>& roundness_shapes() {
  static const std::vector<StudyShape> shapes{
      regular_shape("triangle", 3), regular_shape("square", 4),  regular_shape("pentagon", 5),
      regular_shape("hexagon", 6),  regular_shape("heptagon", 7), regular_shape("octagon", 8),
      regular_shape("decagon", 10), regular_shape("circle", 0)};
  return shapes;
}

std::optional<StudyShape> find_shape(std::string_view item) {
  for (const StudyShape& s : roundness_shapes())
    if (s.name == item) return s;
  if (item == "cross") return cross_shape();
  if (auto r = rectangle_shape(item)) return r;
  return outline_shape(item);
}

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names{"quick", "default", "paper"};
  return names;
}

namespace {

std::vector<std::string> all_shape_names() {
  std::vector<std::string> out;
  for (const StudyShape& s : roundness_shapes()) out.push_back(s.name);
  return out;
}

std::vector<std::string> all_configuration_names() {
  std::vector<std::string> out;
  for (const StudyConfiguration& c : fidelity_configurations()) out.push_back(c.name);
  return out;
}

// The keys a study sets itself for every case, with the option that sets them; a --set of
// one of them would make the case disagree with its name and its row in summary.csv.
std::vector<std::pair<std::string, std::string>> study_keys(StudyKind kind) {
  std::vector<std::pair<std::string, std::string>> keys{
      {"particles.shape", "--shapes"},   {"particles.sides", "--shapes"},  {"particles.aspect_ratio", "--shapes"},
      {"particles.vertices", "--shapes"}, {"particles.vertices_file", "--shapes"}, {"particles.count", "--count"},
      {"hopper.base_angle", "--angles"}, {"hopper.orifice", "--orifices"}, {"simulation.seed", "--repeats"}};
  if (kind == StudyKind::clogging) keys.emplace_back("clogging.avalanches", "--avalanches");
  if (kind == StudyKind::profiles) keys.emplace_back("simulation.end_time", "--end-time");
  if (kind != StudyKind::fidelity) {
    keys.emplace_back("subspheres.model", "--model");
    return keys;
  }
  std::set<std::string> configured;
  for (const StudyConfiguration& c : fidelity_configurations())
    for (const std::string& set : c.sets) configured.insert(set.substr(0, set.find('=')));
  for (const std::string& key : configured) keys.emplace_back(key, "--configurations");
  return keys;
}

// The study's model keys: --model's, or each configuration's.
std::vector<std::vector<std::string>> model_sets(const StudySettings& s) {
  if (s.kind != StudyKind::fidelity) return {{fmt::format("subspheres.model=\"{}\"", s.model)}};
  std::vector<std::vector<std::string>> out;
  for (const std::string& name : s.configurations) out.push_back(find_configuration(name)->sets);
  return out;
}

// A double as a TOML float (with a decimal point or an exponent), so that the case reader
// sees the type it expects.
std::string toml_float(double x) {
  std::string s = fmt::format("{}", x);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

const std::vector<std::string>& clogging_silo_sets() {
  static const std::vector<std::string> sets{
      "particles.area=6.5e-6",         "hopper.width=0.05",           "hopper.height=0.25",
      "hopper.refill=true",            "clogging.unclog=\"blow\"",    "clogging.detect_time=0.2",
      "clogging.blow_acceleration=100.0", "clogging.blow_duration=0.02", "simulation.end_time=60.0",
      "output.frame_interval=0.0"};
  return sets;
}

namespace {

constexpr double silo_grain_area = 6.5e-6;  // m^2, particles.area of the silos' grains (the default)

double widest(const std::vector<double>& orifices) {
  return orifices.empty() ? 0.0 : *std::max_element(orifices.begin(), orifices.end());
}

}  // namespace

double silo_equivalent_diameter() { return std::sqrt(4.0 * silo_grain_area / std::numbers::pi); }

double beverloo_flat_silo_width(const std::vector<double>& orifices) { return std::max(0.1, 2.5 * widest(orifices)); }

std::vector<std::string> beverloo_flat_silo_sets(const std::vector<double>& orifices) {
  return {fmt::format("hopper.width={}", toml_float(beverloo_flat_silo_width(orifices))), "hopper.clog_time=0.5"};
}

int beverloo_flat_silo_count(const std::vector<double>& orifices, int count) {
  const double bed_solid_fraction = 0.82;  // a poured bed of discs
  const double bed_area = beverloo_flat_silo_width(orifices) * 2.0 * widest(orifices);
  return std::max(count, static_cast<int>(std::ceil(bed_solid_fraction * bed_area / silo_grain_area)));
}

double profiles_silo_width(double widest_orifice) {
  const double d = silo_equivalent_diameter();
  const double opening = std::max(0.0, widest_orifice - 1.5 * d);
  const double outflow = 0.85 * std::sqrt(standard_gravity) * std::pow(opening, 1.5) / silo_grain_area;  // particles/s
  const double supply_per_metre = std::sqrt(standard_gravity / (2.0 * d)) / d;                 // particles/s per m of W
  return std::max(4.0 * widest_orifice, 2.0 * outflow / supply_per_metre);
}

std::vector<std::string> profiles_silo_sets(const std::vector<double>& orifices) {
  return {fmt::format("particles.area={}", silo_grain_area), fmt::format("hopper.width={}", toml_float(profiles_silo_width(widest(orifices)))),
          "hopper.refill=true", "output.frame_interval=0.0"};
}

// Particle counts: quick is the CI scale (a 300-particle case takes seconds on one core),
// default is the examples' 2000, paper is the reference hopper of docs/validation.md (a bed
// about 0.25 m high, about 0.11 M sub-spheres), i.e. 4000 particles.
std::optional<StudySettings> preset_settings(StudyKind kind, std::string_view preset) {
  StudySettings s;
  s.kind = kind;
  s.preset = std::string(preset);
  if (preset == "quick") {
    s.count = 300;
    s.repeats = 2;
  } else if (preset == "default") {  // the paper's 24 cases, one seed each; --repeats for spreads
    s.count = 2000;
    s.repeats = 1;
  } else if (preset == "paper") {
    s.count = 4000;
    s.repeats = 3;
  } else {
    return std::nullopt;
  }
  if (kind == StudyKind::clogging) {
    // The clogging silo (150 grains, refilled) at outlets of 3-4.5 d_eq, where discs and
    // hexagons clog after tens to hundreds of grains; quick is a check of a few avalanches (minutes).
    const double d = silo_equivalent_diameter();
    s.shapes = {"circle", "hexagon"};
    s.base_angles = {0.0};
    s.count = 150;
    if (preset == "quick") {
      s.count = 80;
      s.orifices = {3.0 * d, 3.5 * d};
      s.repeats = 1;
      s.avalanches = 3;
    } else {
      s.orifices = {3.0 * d, 3.5 * d, 4.0 * d, 4.5 * d};
      s.repeats = preset == "paper" ? 3 : 1;
      s.avalanches = preset == "paper" ? 300 : 100;
    }
  } else if (kind == StudyKind::profiles) {
    // Discs in the refilled flat silo at 5-10 d_eq, where discs rarely clog; quick is a check
    // of two widths (seconds).
    const double d = silo_equivalent_diameter();
    s.shapes = {"circle"};
    s.base_angles = {0.0};
    s.repeats = preset == "paper" ? 3 : 1;
    if (preset == "quick") {
      s.count = 500;
      s.orifices = {5.0 * d, 7.0 * d};
      s.end_time = 1.5;
    } else {
      s.count = preset == "paper" ? 5000 : 3000;
      s.orifices = {5.0 * d, 6.0 * d, 7.0 * d, 8.0 * d, 9.0 * d, 10.0 * d};
      s.end_time = preset == "paper" ? 10.0 : 5.0;
    }
  } else if (kind != StudyKind::beverloo) {
    s.shapes = all_shape_names();
    s.base_angles = {65.0, 70.0, 75.0};
    // 40 mm (13.9 d_eq), as docs/validation.md advises: through the 25 mm of the example
    // cases squares and pentagons clog in the default preset, which leaves no flow rate to
    // compare by roundness. `--orifices` sets others.
    s.orifices = {0.040};
    if (kind == StudyKind::fidelity) {
      s.model.clear();
      s.configurations = all_configuration_names();
    }
  } else {
    // Beverloo: discs through D/d_eq = 7 to 14 (d_eq = 2.877 mm), wide enough not to clog.
    s.shapes = {"circle"};
    s.base_angles = {70.0};
    s.orifices = {0.020, 0.025, 0.030, 0.035, 0.040};
  }
  return s;
}

std::vector<std::string> validate(const StudySettings& s) {
  std::vector<std::string> e;
  if (s.shapes.empty())
    e.push_back(fmt::format("--shapes: the list is empty; expected one or more of {}", fmt::join(all_shape_names(), ",")));
  std::set<std::string> seen;
  for (const std::string& item : s.shapes) {
    const auto shape = find_shape(item);
    if (!shape)
      e.push_back(fmt::format("--shapes: \"{}\" is not a shape; expected one or more of {}, rectangle:<aspect ratio "
                              ">= 1> (e.g. rectangle:3) or a vertices file <path>.csv",
                              item, fmt::join(all_shape_names(), ",")));
    else if (!seen.insert(shape->name).second)
      e.push_back(fmt::format("--shapes: \"{}\" is listed twice (as {}); list each shape once", item, shape->name));
  }
  const bool flat_only = s.kind == StudyKind::clogging || s.kind == StudyKind::profiles;
  if (flat_only) {
    if (s.base_angles != std::vector<double>{0.0})
      e.push_back(fmt::format("--angles: the {} study runs the flat-bottomed silo (base angle 0); leave --angles out",
                              to_string(s.kind)));
  } else {
    // The Beverloo study runs the flat-bottomed silo at angle 0 as well.
    const bool flat = s.kind == StudyKind::beverloo;
    if (s.base_angles.empty()) e.push_back("--angles: the list is empty; expected base angles in degrees, e.g. 65,70,75");
    for (double a : s.base_angles)
      if (!((flat ? a >= 0.0 : a > 0.0) && a < 90.0))
        e.push_back(fmt::format("--angles: {} is not a base angle; expected degrees in {}", a,
                                flat ? "[0, 90) (0: the flat-bottomed silo)" : "(0, 90)"));
    if (std::set<double>(s.base_angles.begin(), s.base_angles.end()).size() != s.base_angles.size())
      e.push_back("--angles: an angle is listed twice; list each once");
  }
  if (s.kind == StudyKind::clogging && s.avalanches < 1)
    e.push_back(fmt::format("--avalanches: {}; expected at least 1 avalanche per case", s.avalanches));
  if (s.kind != StudyKind::clogging && s.avalanches != 0)
    e.push_back("--avalanches: only `sipdem study clogging` counts avalanches");
  if (s.kind == StudyKind::profiles && !(s.end_time > 0.0 && std::isfinite(s.end_time)))
    e.push_back(fmt::format("--end-time: {}; expected the simulated seconds of each case, > 0", s.end_time));
  if (s.kind != StudyKind::profiles && s.end_time != 0.0)
    e.push_back("--end-time: only `sipdem study profiles` sets it; use --set simulation.end_time=<s>");
  if (s.orifices.empty()) e.push_back("--orifices: the list is empty; expected orifice widths in m, e.g. 0.02,0.03");
  for (double d : s.orifices)
    if (!(d > 0.0)) e.push_back(fmt::format("--orifices: {} is not an orifice width; expected metres > 0", d));
  if (std::set<double>(s.orifices.begin(), s.orifices.end()).size() != s.orifices.size())
    e.push_back("--orifices: a width is listed twice; list each once");
  if (s.repeats < 1) e.push_back(fmt::format("--repeats: {}; expected at least 1 seed per case", s.repeats));
  if (s.count < 1) e.push_back(fmt::format("--count: {}; expected at least 1 particle per case", s.count));
  if (s.kind == StudyKind::fidelity) {
    const std::string allowed = fmt::format("{}", fmt::join(all_configuration_names(), ","));
    if (!s.model.empty())
      e.push_back(fmt::format("--model: the fidelity study sets subspheres.model in each configuration; choose "
                              "configurations with --configurations (one or more of {})",
                              allowed));
    if (s.configurations.empty())
      e.push_back(fmt::format("--configurations: the list is empty; expected one or more of {}", allowed));
    std::set<std::string> listed;
    for (const std::string& name : s.configurations) {
      if (!find_configuration(name))
        e.push_back(fmt::format("--configurations: \"{}\" is not a configuration; expected one or more of {}", name,
                                allowed));
      else if (!listed.insert(name).second)
        e.push_back(fmt::format("--configurations: \"{}\" is listed twice; list each configuration once", name));
    }
  } else {
    if (s.model != "rigid" && s.model != "siphpm")
      e.push_back(fmt::format("--model: \"{}\"; expected rigid or siphpm", s.model));
    if (!s.configurations.empty())
      e.push_back("--configurations: only `sipdem study fidelity` runs configurations");
  }
  for (const std::string& set : s.sets) {
    const std::string key = set.substr(0, set.find('='));
    for (const auto& [k, option] : study_keys(s.kind))
      if (key == k) e.push_back(fmt::format("--set {}: the study sets {} for every case; use {} instead", set, k, option));
  }
  return e;
}

std::vector<StudyCase> study_cases(const StudySettings& s) {
  std::vector<StudyCase> out;
  const auto models = model_sets(s);
  for (size_t m = 0; m < models.size(); ++m) {
    const std::string prefix = s.kind == StudyKind::fidelity ? s.configurations[m] + "/" : "";
    for (const std::string& item : s.shapes) {
      const StudyShape shape = *find_shape(item);
      const std::string& name = shape.name;
      for (double angle : s.base_angles)
        for (double orifice : s.orifices)
          for (int seed = 1; seed <= s.repeats; ++seed) {
            StudyCase c;
            c.shape = name;
            c.sides = shape.sides;
            c.base_angle = angle;
            c.orifice = orifice;
            c.seed = seed;
            if (s.kind == StudyKind::fidelity) c.configuration = s.configurations[m];
            // The orifice is part of the name only where the study varies it.
            c.name = prefix + (s.orifices.size() > 1
                                   ? fmt::format("{}_a{:g}_D{:g}_s{}", name, angle, orifice * 1e3, seed)
                                   : fmt::format("{}_a{:g}_s{}", name, angle, seed));
            c.sets = shape.sets;
            const bool flat_beverloo = s.kind == StudyKind::beverloo && angle == 0.0;
            c.sets.push_back(
                fmt::format("particles.count={}", flat_beverloo ? beverloo_flat_silo_count(s.orifices, s.count) : s.count));
            c.sets.push_back(fmt::format("hopper.base_angle={}", toml_float(angle)));
            c.sets.push_back(fmt::format("hopper.orifice={}", toml_float(orifice)));
            c.sets.push_back(fmt::format("simulation.seed={}", seed));
            c.sets.insert(c.sets.end(), models[m].begin(), models[m].end());
            if (s.kind == StudyKind::clogging) {
              c.sets.push_back(fmt::format("clogging.avalanches={}", s.avalanches));
              c.sets.insert(c.sets.end(), clogging_silo_sets().begin(), clogging_silo_sets().end());
            }
            if (s.kind == StudyKind::profiles) {
              c.sets.push_back(fmt::format("simulation.end_time={}", toml_float(s.end_time)));
              const auto silo = profiles_silo_sets(s.orifices);
              c.sets.insert(c.sets.end(), silo.begin(), silo.end());
            }
            if (flat_beverloo) {
              const auto silo = beverloo_flat_silo_sets(s.orifices);
              c.sets.insert(c.sets.end(), silo.begin(), silo.end());
            }
            c.sets.insert(c.sets.end(), s.sets.begin(), s.sets.end());
            out.push_back(std::move(c));
          }
    }
  }
  return out;
}

std::vector<StudyProbe> study_probes(const StudySettings& s) {
  std::vector<StudyProbe> out;
  if (s.kind != StudyKind::fidelity) return out;
  const auto models = model_sets(s);
  for (size_t m = 0; m < models.size(); ++m)
    for (const std::string& item : s.shapes) {
      const StudyShape shape = *find_shape(item);
      StudyProbe p{s.configurations[m] + "/" + shape.name, s.configurations[m], shape.name, shape.sides, shape.sets};
      p.sets.insert(p.sets.end(), models[m].begin(), models[m].end());
      p.sets.insert(p.sets.end(), s.sets.begin(), s.sets.end());
      out.push_back(std::move(p));
    }
  return out;
}

std::string base_case_text() {
  return "# The base case of a sipdem study: every other key at its default (docs/case-file.md).\n"
         "# Each case's own values are passed to `sipdem run` as --set overrides; they are\n"
         "# listed in the case's summary.json under \"inputs\".\n"
         "[simulation]\n"
         "threads = 1  # cases run side by side, one thread each\n";
}

namespace {

template <class T>
toml::array to_array(const std::vector<T>& v) {
  toml::array a;
  for (const T& x : v) a.push_back(x);
  return a;
}

}  // namespace

std::string study_file_text(const StudySettings& s) {
  toml::table study{{"kind", to_string(s.kind)},
                    {"preset", s.preset},
                    {"shapes", to_array(s.shapes)},
                    {"base_angles", to_array(s.base_angles)},
                    {"orifices", to_array(s.orifices)},
                    {"repeats", s.repeats},
                    {"count", s.count},
                    {"set", to_array(s.sets)}};
  if (s.kind == StudyKind::fidelity)
    study.insert("configurations", to_array(s.configurations));
  else
    study.insert("model", s.model);
  if (s.kind == StudyKind::clogging) study.insert("avalanches", s.avalanches);
  if (s.kind == StudyKind::profiles) study.insert("end_time", s.end_time);
  std::ostringstream os;
  os << "# The resolved settings of a sipdem study. Rerun it exactly (finished cases are kept) with\n"
     << "#   sipdem study " << to_string(s.kind) << " --study <this file> --out <its directory>\n"
     << toml::table{{"study", study}} << "\n";
  return os.str();
}

namespace {

// Reads [study] key by key; each problem becomes a message naming the file, line and key.
class StudyReader {
 public:
  StudyReader(const toml::table& t, std::string source, std::vector<std::string>& errors)
      : t_(t), source_(std::move(source)), errors_(errors) {}

  template <class T>
  void scalar(const std::string& key, T& out, const char* expected) {
    const toml::node* n = t_.get(key);
    if (!n) return missing(key);
    if (auto v = n->value<T>())
      out = *v;
    else
      error(key, n, fmt::format("expected {}", expected));
  }

  template <class T>
  void list(const std::string& key, std::vector<T>& out, const char* expected) {
    const toml::node* n = t_.get(key);
    if (!n) return missing(key);
    const toml::array* a = n->as_array();
    if (!a) return error(key, n, fmt::format("expected an array of {}", expected));
    out.clear();
    for (const toml::node& item : *a) {
      if (auto v = item.value<T>())
        out.push_back(*v);
      else
        return error(key, &item, fmt::format("expected an array of {}", expected));
    }
  }

  void unknown_keys(const std::vector<std::string>& known) {
    for (const auto& [k, n] : t_)
      if (std::find(known.begin(), known.end(), k.str()) == known.end())
        error(std::string(k.str()), &n, fmt::format("unknown key; expected one of {}", fmt::join(known, ", ")));
  }

 private:
  void missing(const std::string& key) {
    errors_.push_back(fmt::format("{}: study.{}: missing; rewrite the file with `sipdem study` (it writes study.toml)",
                                  source_, key));
  }
  void error(const std::string& key, const toml::node* n, const std::string& message) {
    errors_.push_back(fmt::format("{}:{}: study.{}: {}", source_, n->source().begin.line, key, message));
  }

  const toml::table& t_;
  std::string source_;
  std::vector<std::string>& errors_;
};

}  // namespace

StudyFileRead parse_study_file(const std::string& text, const std::string& source_name) {
  StudyFileRead out;
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    out.errors.push_back(fmt::format("{}:{}: {}; expected a study.toml written by `sipdem study`", source_name,
                                     e.source().begin.line, e.description()));
    return out;
  }
  const toml::table* t = root["study"].as_table();
  if (!t) {
    out.errors.push_back(fmt::format("{}: no [study] table; expected a study.toml written by `sipdem study`", source_name));
    return out;
  }
  StudyReader rd(*t, source_name, out.errors);
  std::string kind;
  rd.scalar("kind", kind, "\"roundness\", \"beverloo\", \"fidelity\", \"clogging\" or \"profiles\"");
  if (kind == "profiles")
    out.settings.kind = StudyKind::profiles;
  else if (kind == "clogging")
    out.settings.kind = StudyKind::clogging;
  else if (kind == "beverloo")
    out.settings.kind = StudyKind::beverloo;
  else if (kind == "fidelity")
    out.settings.kind = StudyKind::fidelity;
  else if (kind != "roundness" && !kind.empty())
    out.errors.push_back(fmt::format("{}: study.kind: \"{}\"; expected \"roundness\", \"beverloo\", \"fidelity\", \"clogging\" or \"profiles\"",
                                     source_name, kind));
  StudySettings& s = out.settings;
  const bool fidelity = s.kind == StudyKind::fidelity;
  rd.scalar("preset", s.preset, "a preset name");
  rd.list("shapes", s.shapes, "shape names, rectangle:<aspect ratio> or vertices file paths");
  rd.list("base_angles", s.base_angles, "angles in degrees");
  rd.list("orifices", s.orifices, "widths in m");
  rd.scalar("repeats", s.repeats, "an integer");
  rd.scalar("count", s.count, "an integer");
  if (fidelity) {
    s.model.clear();
    rd.list("configurations", s.configurations, "configuration names");
  } else {
    rd.scalar("model", s.model, "\"rigid\" or \"siphpm\"");
  }
  rd.list("set", s.sets, "\"section.key=value\" strings");
  std::vector<std::string> known{"kind", "preset", "shapes", "base_angles", "orifices", "repeats", "count",
                                 fidelity ? "configurations" : "model", "set"};
  if (s.kind == StudyKind::clogging) {
    rd.scalar("avalanches", s.avalanches, "an integer");
    known.push_back("avalanches");
  }
  if (s.kind == StudyKind::profiles) {
    rd.scalar("end_time", s.end_time, "seconds");
    known.push_back("end_time");
  }
  rd.unknown_keys(known);
  return out;
}

}  // namespace sipdem::study
