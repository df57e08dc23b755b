#include "sipdem/io/case_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <numbers>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "sipdem/geometry/simple_polygon.hpp"
#include "sipdem/scenario/clogging.hpp"
#include "sipdem/scenario/hopper_geometry.hpp"

namespace sipdem {

std::string CaseError::text() const { return fmt::format("{}: {}: {}", where, key, message); }

namespace {

// Edit distance, for "did you mean" on unknown keys.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string node_text(const toml::node& n) {
  std::ostringstream os;
  if (const auto* s = n.as_string()) os << '"' << s->get() << '"';
  else if (const auto* f = n.as_floating_point()) {  // shortest form, but still visibly a float: 6.0, 1e-05
    std::string t = fmt::format("{}", f->get());
    if (t.find_first_of(".eni") == std::string::npos) t += ".0";
    os << t;
  }
  else if (n.is_table()) os << "a table";
  else if (n.is_array()) os << "an array";
  else n.visit([&](auto&& v) { os << v; });
  return os.str();
}

// The schema: for each section, its keys in the order they are documented.
const std::vector<std::pair<std::string, std::vector<std::string>>>& schema() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> s = {
      {"simulation", {"seed", "dt", "end_time", "threads", "skin"}},
      {"particles", {"shape", "sides", "aspect_ratio", "vertices", "vertices_file", "area", "count", "density", "thickness",
                     "representation", "rounding"}},
      {"subspheres", {"model", "diameter", "placement", "circle", "spacing", "mass_fraction", "restoring_stiffness", "restoring_damping",
                      "restoring_reaction", "restoring_integrator"}},
      {"contact", {"stiffness", "restitution", "friction", "wall_friction", "damping"}},
      {"hopper", {"width", "height", "base_angle", "orifice", "clog_time", "refill"}},
      {"obstacle", {"shape", "diameter", "length", "height"}},
      {"clogging", {"unclog", "detect_time", "avalanches", "blow_acceleration", "blow_duration", "vibrate_amplitude",
                    "vibrate_frequency", "vibrate_duration", "kinetic_energy_threshold"}},
      {"outlet", {"bins", "band"}},
      {"output", {"dir", "series_interval", "frame_interval", "colour", "checkpoint_interval", "checkpoint_wall_interval"}},
  };
  return s;
}

// The keys of a [[species]] table: the shape and material keys of [particles], and its share.
const std::vector<std::string>& species_keys() {
  static const std::vector<std::string> k = {"name", "shape", "sides", "aspect_ratio", "vertices", "vertices_file",
                                             "area", "density", "friction", "fraction", "count", "size_distribution",
                                             "spread"};
  return k;
}
// Those that [particles] loses to the [[species]] when a case has them.
const std::vector<std::string> species_shape_keys = {"shape", "sides", "aspect_ratio", "vertices", "vertices_file",
                                                     "area", "density"};

class Reader {
 public:
  Reader(const toml::table& root, std::string file, const std::map<std::string, std::string>& set_origin,
         std::vector<CaseError>& errors)
      : root_(root), file_(std::move(file)), set_origin_(set_origin), errors_(errors) {}

  std::string where(const std::string& key, const toml::node* n) const {
    if (auto it = set_origin_.find(key); it != set_origin_.end()) return it->second;
    // A section that only a --set brought in ("--set nosuch.key=1") has no line in the file.
    if (key.find('.') == std::string::npos && !(n && n->source().begin.line > 0))
      for (const auto& [k, arg] : set_origin_)
        if (k.rfind(key + ".", 0) == 0) return arg;
    if (n && n->source().begin.line > 0) return fmt::format("{}:{}", file_, n->source().begin.line);
    return file_;
  }

  void error(const std::string& key, const toml::node* n, std::string message) {
    errors_.push_back({where(key, n), key, std::move(message)});
  }
  // An error at a place the caller names ("grain.csv:4").
  void error_at(std::string place, const std::string& key, std::string message) {
    errors_.push_back({std::move(place), key, std::move(message)});
  }
  const std::string& file() const { return file_; }

  // An error between keys, placed at the first of `at` that the file (or a --set) gives;
  // an empty `key` names that one.
  void error_near(std::string key, std::initializer_list<std::pair<const char*, const char*>> at,
                  std::string message) {
    for (const auto& [sec, k] : at)  // a --set first: it is the newest word on the matter
      if (set_origin_.count(path(sec, k))) {
        errors_.push_back({set_origin_.at(path(sec, k)), key.empty() ? path(sec, k) : key, message});
        return;
      }
    for (const auto& [sec, k] : at)
      if (const toml::node* n = find(sec, k)) {
        const std::string p = path(sec, k);
        errors_.push_back({where(p, n), key.empty() ? p : key, std::move(message)});
        return;
      }
    errors_.push_back({file_, key.empty() ? path(at.begin()->first, at.begin()->second) : key, std::move(message)});
  }

  const toml::node* find(const std::string& section, const std::string& key) const {
    const toml::table* t = table(section);
    return t ? t->get(key) : nullptr;
  }
  // A section's table: a [section] of the root, or one of the [[species]] ("species[2]").
  const toml::table* table(const std::string& section) const {
    if (auto it = tables_.find(section); it != tables_.end()) return it->second;
    return root_[section].as_table();
  }
  void add_table(const std::string& section, const toml::table* t) { tables_[section] = t; }
  const toml::array* species() const { return root_["species"].as_array(); }
  static std::string path(const std::string& section, const std::string& key) { return section + "." + key; }

  // A number with a range check. `auto_ok` allows the string "auto" (returns nullopt).
  std::optional<double> number(const std::string& sec, const std::string& key, std::optional<double> fallback,
                               const std::function<bool(double)>& valid, const std::string& expected,
                               const std::string& example, bool auto_ok = false) {
    const toml::node* n = find(sec, key);
    if (!n) return fallback;
    const std::string k = path(sec, key);
    if (auto_ok && n->is_string() && n->as_string()->get() == "auto") return std::nullopt;
    if (!n->is_number()) {
      error(k, n, fmt::format("found {}; expected {}{}. Write for example {} = {}", node_text(*n), expected,
                              auto_ok ? " or \"auto\"" : "", key, example));
      return fallback;
    }
    const double v = *n->value<double>();
    if (!std::isfinite(v) || !valid(v)) {
      error(k, n, fmt::format("{} is out of range; expected {}. Write for example {} = {}", node_text(*n), expected,
                              key, example));
      return fallback;
    }
    return v;
  }

  double number_or(const std::string& sec, const std::string& key, double fallback,
                   const std::function<bool(double)>& valid, const std::string& expected, const std::string& example) {
    return number(sec, key, fallback, valid, expected, example).value_or(fallback);
  }

  int64_t integer(const std::string& sec, const std::string& key, int64_t fallback, int64_t lo, int64_t hi,
                  const std::string& example) {
    const toml::node* n = find(sec, key);
    if (!n) return fallback;
    const std::string expected = fmt::format("a whole number from {} to {}", lo, hi);
    if (!n->is_integer()) {
      error(path(sec, key), n, fmt::format("found {}; expected {}. Write for example {} = {}", node_text(*n), expected,
                                           key, example));
      return fallback;
    }
    const int64_t v = *n->value<int64_t>();
    if (v < lo || v > hi) {
      error(path(sec, key), n,
            fmt::format("{} is out of range; expected {}. Write for example {} = {}", v, expected, key, example));
      return fallback;
    }
    return v;
  }

  bool flag(const std::string& sec, const std::string& key, bool fallback) {
    const toml::node* n = find(sec, key);
    if (!n) return fallback;
    if (!n->is_boolean()) {
      error(path(sec, key), n,
            fmt::format("found {}; expected true or false. Write for example {} = {}", node_text(*n), key, fallback));
      return fallback;
    }
    return *n->value<bool>();
  }

  std::string choice(const std::string& sec, const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& options) {
    const toml::node* n = find(sec, key);
    if (!n) return fallback;
    std::vector<std::string> quoted;
    for (const auto& o : options) quoted.push_back("\"" + o + "\"");
    if (!n->is_string() || std::find(options.begin(), options.end(), n->as_string()->get()) == options.end()) {
      error(path(sec, key), n,
            fmt::format("found {}; expected one of {}. Write for example {} = \"{}\"", node_text(*n), join(quoted), key,
                        fallback));
      return fallback;
    }
    return n->as_string()->get();
  }

  std::string text(const std::string& sec, const std::string& key, const std::string& fallback) {
    const toml::node* n = find(sec, key);
    if (!n) return fallback;
    if (!n->is_string() || n->as_string()->get().empty()) {
      error(path(sec, key), n,
            fmt::format("found {}; expected a non-empty string. Write for example {} = \"{}\"", node_text(*n), key,
                        fallback));
      return fallback;
    }
    return n->as_string()->get();
  }

  void unknown_keys() {
    std::vector<std::string> sections;
    for (const auto& [s, keys] : schema()) sections.push_back(s);
    for (auto&& [k, v] : root_) {
      const std::string name(k.str());
      auto it = std::find_if(schema().begin(), schema().end(), [&](auto& e) { return e.first == name; });
      if (name == "species") {
        unknown_species_keys(v);
        continue;
      }
      if (it == schema().end()) {
        if (!v.is_table()) {  // a key above the first [section] line
          std::string home = home_of(name, "");
          if (home.empty()) home = fmt::format("; put it below one of [{}] or remove it", join(sections));
          error(name, &v, fmt::format("unknown top-level key {} = {}; expected every key inside a section{}", name,
                                      node_text(v), home));
          continue;
        }
        error(name, &v, fmt::format("unknown section [{}]{}; expected one of the sections [{}]: fix the spelling or "
                                    "remove the section",
                                    name, suggest(name, sections), join(sections)));
        continue;
      }
      const toml::table* t = v.as_table();
      if (!t) {
        error(name, &v, fmt::format("found {} = {}; expected a section: write [{}] on its own line, then its keys",
                                    name, node_text(v), name));
        continue;
      }
      for (auto&& [kk, vv] : *t) {
        const std::string key(kk.str());
        if (std::find(it->second.begin(), it->second.end(), key) != it->second.end()) continue;
        std::string hint = suggest(key, it->second);
        if (hint.empty()) hint = home_of(key, name);
        error(path(name, key), &vv,
              fmt::format("unknown key {}{}; expected one of the keys of [{}]: {}; fix the spelling or remove the line",
                          key, hint, name, join(it->second)));
      }
    }
  }

 private:
  // [[species]]: an array of tables, each with the keys of species_keys().
  void unknown_species_keys(const toml::node& v) {
    const toml::array* a = v.as_array();
    if (!a || !a->is_array_of_tables() || a->empty()) {
      error("species", &v, fmt::format("found species = {}; expected [[species]] tables, each on its own [[species]] "
                                       "line followed by its keys",
                                       node_text(v)));
      return;
    }
    for (size_t k = 0; k < a->size(); ++k)
      for (auto&& [kk, vv] : *(*a)[k].as_table()) {
        const std::string key(kk.str());
        if (std::find(species_keys().begin(), species_keys().end(), key) != species_keys().end()) continue;
        error(fmt::format("species[{}].{}", k + 1, key), &vv,
              fmt::format("unknown key {}{}; expected one of the keys of [[species]]: {}; fix the spelling or remove "
                          "the line",
                          key, suggest(key, species_keys()), join(species_keys())));
      }
  }

  // " (did you mean X?)" for the nearest option within two edits (and fewer edits than the name has letters).
  static std::string suggest(const std::string& name, const std::vector<std::string>& options) {
    const std::string* best = nullptr;
    size_t best_d = std::min<size_t>(2, name.size() > 1 ? name.size() - 1 : 0);
    for (const auto& o : options) {
      const size_t d = edit_distance(name, o);
      if (d <= best_d && (!best || d < best_d)) best = &o, best_d = d;
    }
    return best ? fmt::format(" (did you mean {}?)", *best) : "";
  }

  // " (it belongs in [S]; move it below the [S] line)" where `key` is a key of another section.
  static std::string home_of(const std::string& key, const std::string& here) {
    for (const auto& [sec, keys] : schema())
      if (sec != here && std::find(keys.begin(), keys.end(), key) != keys.end())
        return fmt::format(" ({} belongs in [{}]; move it below the [{}] line)", key, sec, sec);
    return "";
  }

  const toml::table& root_;
  std::map<std::string, const toml::table*> tables_;
  std::string file_;
  const std::map<std::string, std::string>& set_origin_;
  std::vector<CaseError>& errors_;
};

auto positive = [](double v) { return v > 0.0; };

// The largest [[species]] spread: d_eq stays positive under "uniform" (spread < 1/sqrt 3).
constexpr double max_spread = 0.5;

// One "x,y" per line of a vertices file; blank lines and lines starting with # are skipped.
bool read_vertices_file(Reader& rd, const std::string& sec, ParticlesDef& p, const toml::node* n) {
  namespace fs = std::filesystem;
  const std::string key = Reader::path(sec, "vertices_file");
  const fs::path given(p.vertices_file);
  const fs::path path = given.is_absolute() ? given : fs::path(rd.file()).parent_path() / given;
  p.vertices_file = path.lexically_normal().string();
  std::ifstream in(path);
  if (!in) {
    rd.error(key, n, fmt::format("cannot read {}; expected a text file of one x,y vertex per line, the path relative "
                                 "to the case file: check the path",
                                 p.vertices_file));
    return false;
  }
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    double x = 0.0, y = 0.0;
    char comma = 0, rest = 0;
    std::istringstream ls(line);
    if (!(ls >> x >> comma >> y) || comma != ',' || (ls >> rest) || !std::isfinite(x) || !std::isfinite(y)) {
      rd.error_at(fmt::format("{}:{}", p.vertices_file, number), key,
                  fmt::format("found `{}`; expected one vertex as two numbers x,y, for example 0.5,-1.25", line));
      return false;
    }
    p.vertices.push_back({x, y});
    p.vertex_lines.push_back(number);
  }
  return true;
}

// The most vertices an outline may have (its checks take n^2 steps).
constexpr size_t max_outline_vertices = 1000;

// An outline fault at its vertex: the vertex's line in the vertices file or the case file.
void outline_error(Reader& rd, const ParticlesDef& p, const std::string& key, const OutlineFault& f,
                   const std::string& advice) {
  const bool from_file = !p.vertices_file.empty();
  std::string place = from_file ? p.vertices_file : rd.file();
  std::string vertex = "the outline";
  if (f.vertex < p.vertices.size()) {
    place += fmt::format(":{}", p.vertex_lines[f.vertex]);
    vertex = fmt::format("vertex {} ({:g}, {:g})", f.vertex + 1, p.vertices[f.vertex].x, p.vertices[f.vertex].y);
  }
  rd.error_at(place, key,
              fmt::format("{}: {}{}", vertex, f.what,
                          advice.empty() ? "; fix the outline (a simple polygon: no repeated vertex, no crossing "
                                           "sides, some area)"
                                         : advice));
}

// vertices = [[x, y], ...] or vertices_file of [particles] or a [[species]], for shape =
// "vertices"; then the outline checks, each naming the vertex and its line.
void read_outline(Reader& rd, const std::string& sec, ParticlesDef& p) {
  const toml::node* inline_v = rd.find(sec, "vertices");
  const toml::node* file_v = rd.find(sec, "vertices_file");
  const std::string inline_key = Reader::path(sec, "vertices"), file_key = Reader::path(sec, "vertices_file");
  if (p.shape != ShapeKind::vertices) {
    if (inline_v || file_v)
      rd.error(inline_v ? inline_key : file_key, inline_v ? inline_v : file_v,
               "is given but shape is not \"vertices\"; expected shape = \"vertices\" with an outline, or remove "
               "this line");
    return;
  }
  if (inline_v && file_v) {
    rd.error(file_key, file_v, fmt::format("is given together with {}; expected one of them: remove one", inline_key));
    return;
  }
  if (!inline_v && !file_v) {
    rd.error_near(inline_key, {{sec.c_str(), "shape"}},
                  fmt::format("shape = \"vertices\" needs an outline; expected vertices = [[x, y], ...] or "
                              "vertices_file = \"grain.csv\" (one x,y per line) in [{}]",
                              sec));
    return;
  }
  std::string key = inline_key;
  if (file_v) {
    key = file_key;
    const toml::value<std::string>* name = file_v->as_string();
    if (!name || name->get().empty()) {
      rd.error(key, file_v, fmt::format("found {}; expected a file name, for example vertices_file = \"grain.csv\" "
                                        "(relative to the case file)",
                                        node_text(*file_v)));
      return;
    }
    p.vertices_file = name->get();
    if (!read_vertices_file(rd, sec, p, file_v)) return;
  } else {
    const toml::array* a = inline_v->as_array();
    if (!a) {
      rd.error(key, inline_v, fmt::format("found {}; expected a list of vertices, for example vertices = [[0, 0], "
                                          "[3, 0], [3, 1], [0, 1]]",
                                          node_text(*inline_v)));
      return;
    }
    for (const toml::node& e : *a) {
      const toml::array* xy = e.as_array();
      if (!xy || xy->size() != 2 || !(*xy)[0].is_number() || !(*xy)[1].is_number()) {
        rd.error(key, &e, fmt::format("vertex {} is {}; expected [x, y], two numbers", p.vertices.size() + 1,
                                      node_text(e)));
        return;
      }
      p.vertices.push_back({*(*xy)[0].value<double>(), *(*xy)[1].value<double>()});
      p.vertex_lines.push_back(static_cast<int>(e.source().begin.line));
    }
  }
  const size_t before = p.vertices.size();
  if (before > max_outline_vertices) {
    rd.error(key, file_v ? file_v : inline_v,
             fmt::format("{} vertices; expected at most {}: simplify the outline", before, max_outline_vertices));
    return;
  }
  if (const auto f = outline_fault(p.vertices)) outline_error(rd, p, key, *f, "");
}

// The shape and material keys of [particles] or of one [[species]].
void read_shape(Reader& rd, const std::string& sec, ParticlesDef& p) {
  const std::string shape = rd.choice(sec, "shape", "polygon", {"polygon", "circle", "rectangle", "vertices"});
  p.shape = shape == "circle"      ? ShapeKind::circle
            : shape == "rectangle" ? ShapeKind::rectangle
            : shape == "vertices"  ? ShapeKind::vertices
                                   : ShapeKind::polygon;
  p.sides = static_cast<int>(rd.integer(sec, "sides", p.sides, 3, 64, "6"));
  p.aspect_ratio = rd.number_or(sec, "aspect_ratio", p.aspect_ratio, [](double v) { return v >= 1.0; },
                                "a long side over short side >= 1", "3.0");
  read_outline(rd, sec, p);
  p.area = rd.number_or(sec, "area", p.area, positive, "an area in m^2 > 0", "6.5e-6");
  p.density = rd.number_or(sec, "density", p.density, positive, "a density in kg/m^3 > 0", "2500.0");
}

// The [[species]] tables, "species[1]", "species[2]", ... to the Reader.
void read_species(Reader& rd, HopperCase& c) {
  const toml::array* a = rd.species();
  if (!a || !a->is_array_of_tables()) return;
  for (size_t k = 0; k < a->size(); ++k) {
    const std::string sec = fmt::format("species[{}]", k + 1);
    rd.add_table(sec, (*a)[k].as_table());
    SpeciesDef s;
    s.name = rd.text(sec, "name", fmt::format("species{}", k + 1));
    read_shape(rd, sec, s.particles);
    s.friction = rd.number_or(sec, "friction", c.contact.friction, [](double v) { return v >= 0.0; },
                              "a friction coefficient >= 0", "0.5");
    s.fraction = rd.number(sec, "fraction", std::nullopt, [](double v) { return v > 0.0 && v <= 1.0; },
                           "a fraction by number in (0, 1]", "0.5");
    s.count = static_cast<int>(rd.integer(sec, "count", 0, 1, 10000000, "1000"));
    const std::string d = rd.choice(sec, "size_distribution", "none", {"none", "uniform", "lognormal"});
    s.size_distribution = d == "uniform"     ? SizeDistribution::uniform
                          : d == "lognormal" ? SizeDistribution::lognormal
                                             : SizeDistribution::none;
    s.spread = rd.number_or(sec, "spread", 0.0, [](double v) { return v > 0.0 && v <= max_spread; },
                            fmt::format("a relative standard deviation of d_eq in (0, {}]", max_spread), "0.1");
    c.species.push_back(std::move(s));
  }
  // Counts alone give the total.
  int64_t total = 0;
  for (const SpeciesDef& s : c.species) total = s.fraction ? -1 : total < 0 ? -1 : total + s.count;
  if (total > 0 && !rd.find("particles", "count")) c.particles.count = static_cast<int>(std::min<int64_t>(total, INT32_MAX));
}

// [[species]]: [particles] without the shape keys; each species with a fraction or a
// count, all alike; fractions summing to 1 and counts to particles.count; names unique
// and fit for a column name; a spread exactly with a size distribution; and one shape
// only under siphpm (one sub-sphere mass) and refill (a reinsertion of the same shape).
void check_species(Reader& rd, const HopperCase& c) {
  if (c.species.empty()) return;
  for (const std::string& key : species_shape_keys)
    if (const toml::node* n = rd.find("particles", key))
      rd.error(Reader::path("particles", key), n,
               fmt::format("the case has [[species]], each with its own {}; expected {} in each [[species]] table: "
                           "move it there",
                           key, key));
  const bool by_fraction = rd.find("species[1]", "fraction") != nullptr;
  double fractions = 0.0;
  int64_t counts = 0;
  std::vector<std::string> names;
  for (size_t k = 0; k < c.species.size(); ++k) {
    const SpeciesDef& s = c.species[k];
    const std::string sec = fmt::format("species[{}]", k + 1);
    const toml::node* f = rd.find(sec, "fraction");
    const toml::node* n = rd.find(sec, "count");
    if (f && n)
      rd.error(Reader::path(sec, "count"), n, "is given together with fraction; expected one of them: remove one");
    else if (!f && !n)
      rd.error(Reader::path(sec, "fraction"), rd.table(sec),
               "a species needs its share of the particles; expected fraction = 0.5 (by number) or count = 1000 in "
               "this [[species]] table");
    else if ((f != nullptr) != by_fraction)
      rd.error(Reader::path(sec, f ? "fraction" : "count"), f ? f : n,
               fmt::format("species[1] gives its share as a {}; expected every species to give a {}", by_fraction ? "fraction" : "count",
                           by_fraction ? "fraction" : "count"));
    fractions += s.fraction.value_or(0.0);
    counts += s.fraction ? 0 : s.count;
    const bool word = !s.name.empty() && std::all_of(s.name.begin(), s.name.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
    });
    if (const toml::node* nm = rd.find(sec, "name"); nm && !word)
      rd.error(Reader::path(sec, "name"), nm,
               fmt::format("found {}; expected letters, digits and _ only (it names output columns), for example "
                           "name = \"small\"",
                           node_text(*nm)));
    else if (std::find(names.begin(), names.end(), s.name) != names.end())
      rd.error_near(Reader::path(sec, "name"), {{sec.c_str(), "name"}, {sec.c_str(), "shape"}},
                    fmt::format("another species is named \"{}\"; expected a name of its own for each species", s.name));
    names.push_back(s.name);
    const bool spread = rd.find(sec, "spread") != nullptr;
    if (spread && s.size_distribution == SizeDistribution::none)
      rd.error(Reader::path(sec, "spread"), rd.find(sec, "spread"),
               "is given but size_distribution is \"none\"; expected size_distribution = \"uniform\" or \"lognormal\" "
               "with it, or remove this line");
    else if (!spread && s.size_distribution != SizeDistribution::none)
      rd.error(Reader::path(sec, "size_distribution"), rd.find(sec, "size_distribution"),
               fmt::format("size_distribution = \"{}\" needs its spread; expected spread = 0.1 (the relative standard "
                           "deviation of d_eq) in this [[species]] table",
                           to_string(s.size_distribution)));
  }
  const std::string last = fmt::format("species[{}]", c.species.size());
  if (by_fraction && std::abs(fractions - 1.0) > 1e-9)
    rd.error_near(Reader::path(last, "fraction"), {{last.c_str(), "fraction"}},
                  fmt::format("the fractions sum to {:.12g}; expected them to sum to 1 (by number, of particles.count)",
                              fractions));
  if (!by_fraction && counts != c.particles.count)
    rd.error_near("particles.count", {{"particles", "count"}},
                  fmt::format("count = {} but the species' counts sum to {}; expected them equal, or no "
                              "particles.count (the sum is then the total)",
                              c.particles.count, counts));
}

// The shapes to check: [particles], or each [[species]] at its area and, with a size
// distribution, at the smallest area drawn.
std::vector<std::pair<std::string, ParticlesDef>> shape_sections(const HopperCase& c) {
  if (c.species.empty()) return {{"particles", c.particles}};
  std::vector<std::pair<std::string, ParticlesDef>> out;
  const std::vector<SpeciesDef> species = case_species(c);
  for (size_t k = 0; k < species.size(); ++k) {
    const std::string sec = fmt::format("species[{}]", k + 1);
    out.push_back({sec, species[k].particles});
    if (species[k].size_distribution == SizeDistribution::none) continue;
    const std::vector<double> d = species_diameters(species[k], c.simulation.seed, static_cast<int>(k));
    ParticlesDef smallest = species[k].particles;
    const double d_min = *std::min_element(d.begin(), d.end());
    smallest.area = 0.25 * std::numbers::pi * d_min * d_min;
    out.push_back({sec, smallest});
  }
  return out;
}

HopperCase read_case(Reader& rd) {
  HopperCase c;
  auto& s = c.simulation;
  s.seed = static_cast<uint64_t>(rd.integer("simulation", "seed", 1, 0, INT64_MAX, "1"));
  s.dt = rd.number("simulation", "dt", std::nullopt, positive, "a time step in seconds > 0", "\"auto\"", true);
  s.end_time = rd.number_or("simulation", "end_time", s.end_time, positive, "a time in seconds > 0", "20.0");
  s.threads = static_cast<int>(rd.integer("simulation", "threads", 0, 0, 1024, "0"));
  s.skin = rd.number("simulation", "skin", std::nullopt, positive, "a neighbour skin in m > 0", "\"auto\"", true);

  auto& p = c.particles;
  read_shape(rd, "particles", p);
  p.count = static_cast<int>(rd.integer("particles", "count", p.count, 1, 10000000, "2000"));
  p.thickness = rd.number_or("particles", "thickness", p.thickness, positive, "a thickness in m > 0", "2.877e-3");
  p.representation = rd.choice("particles", "representation", "subspheres", {"subspheres", "spheropolygon"}) ==
                             "spheropolygon"
                         ? Representation::spheropolygon
                         : Representation::subspheres;
  p.rounding = rd.number("particles", "rounding", std::nullopt, positive, "a spheropolygon rounding in m > 0",
                         "1.8e-4");

  auto& b = c.subspheres;
  b.model = rd.choice("subspheres", "model", "rigid", {"rigid", "siphpm"}) == "siphpm" ? Model::siphpm : Model::rigid;
  b.diameter = rd.number_or("subspheres", "diameter", b.diameter, positive, "a sub-sphere diameter d_s in m > 0", "3.6e-4");
  const std::string placement = rd.choice("subspheres", "placement", "on_border", {"on_border", "inset", "equal_area"});
  b.placement = placement == "inset" ? Placement::inset
                : placement == "equal_area" ? Placement::equal_area
                                            : Placement::on_border;
  b.circle = rd.choice("subspheres", "circle", "disc", {"disc", "ring"}) == "ring" ? CircleCover::ring : CircleCover::disc;
  b.spacing = rd.number_or("subspheres", "spacing", b.spacing, [](double v) { return v > 0.0 && v <= 1.0; },
                           "a largest centre spacing in units of d_s, in (0, 1]", "1.0");
  b.mass_fraction = rd.number_or("subspheres", "mass_fraction", b.mass_fraction, [](double v) { return v > 0.0 && v <= 1.0; },
                                 "a fraction in (0, 1] (m_p = mass_fraction M / N_s)", "0.05");
  b.restoring_stiffness = rd.number("subspheres", "restoring_stiffness", std::nullopt, positive,
                                    "a restoring stiffness k_r in N/m > 0", "\"auto\"", true);
  b.restoring_damping = rd.number("subspheres", "restoring_damping", std::nullopt, [](double v) { return v >= 0.0; },
                                  "a restoring damping eta_r in N s/m >= 0", "\"auto\"", true);
  b.restoring_reaction = rd.flag("subspheres", "restoring_reaction", b.restoring_reaction);
  b.restoring_integrator = rd.choice("subspheres", "restoring_integrator", "exact", {"exact", "explicit"}) == "explicit"
                               ? RestoringIntegrator::explicit_
                               : RestoringIntegrator::exact;

  auto& k = c.contact;
  k.stiffness = rd.number("contact", "stiffness", std::nullopt, positive, "a stiffness k_c in N/m > 0", "\"auto\"", true);
  k.restitution = rd.number_or("contact", "restitution", k.restitution, [](double v) { return v > 0.0 && v <= 1.0; },
                               "a coefficient of restitution in (0, 1]", "0.5");
  auto non_negative = [](double v) { return v >= 0.0; };
  k.friction = rd.number_or("contact", "friction", k.friction, non_negative, "a friction coefficient >= 0", "0.5");
  k.wall_friction = rd.number_or("contact", "wall_friction", k.wall_friction, non_negative, "a friction coefficient >= 0", "0.5");
  k.damping = rd.choice("contact", "damping", "per_subsphere_pair", {"per_subsphere_pair", "per_host_pair"}) ==
                      "per_host_pair"
                  ? Damping::per_host_pair
                  : Damping::per_subsphere_pair;
  read_species(rd, c);

  auto& h = c.hopper;
  h.width = rd.number_or("hopper", "width", h.width, positive, "a bin width in m > 0", "0.2");
  h.height = rd.number_or("hopper", "height", h.height, positive, "a bin height in m > 0", "0.65");
  h.base_angle = rd.number_or("hopper", "base_angle", h.base_angle, [](double v) { return v >= 0.0 && v < 90.0; },
                              "an angle in degrees from the horizontal, from 0 (a flat-bottomed silo) to below 90",
                              "70.0");
  h.orifice = rd.number_or("hopper", "orifice", h.orifice, positive, "an orifice width D_o in m > 0", "0.025");
  h.clog_time = rd.number_or("hopper", "clog_time", h.clog_time, positive, "a time in seconds > 0", "2.0");
  h.refill = rd.flag("hopper", "refill", h.refill);

  auto& ob = c.obstacle;
  const std::string obstacle_shape = rd.choice("obstacle", "shape", "none", {"none", "disc", "segment"});
  ob.shape = obstacle_shape == "disc"      ? ObstacleShape::disc
             : obstacle_shape == "segment" ? ObstacleShape::segment
                                           : ObstacleShape::none;
  ob.diameter = rd.number_or("obstacle", "diameter", ob.diameter, positive, "a disc diameter in m > 0", "0.03");
  ob.length = rd.number_or("obstacle", "length", ob.length, positive, "a segment length in m > 0", "0.03");
  ob.height = rd.number_or("obstacle", "height", ob.height, positive,
                           "the height in m > 0 of the obstacle's centre above the orifice", "0.04");

  auto& cl = c.clogging;
  const std::string unclog = rd.choice("clogging", "unclog", "none", {"none", "blow", "vibrate"});
  cl.unclog = unclog == "blow" ? Unclog::blow : unclog == "vibrate" ? Unclog::vibrate : Unclog::none;
  cl.detect_time = rd.number("clogging", "detect_time", std::nullopt, positive,
                             "a time in seconds > 0 without an exit that means a clog", "2.0");
  cl.avalanches = static_cast<int>(rd.integer("clogging", "avalanches", cl.avalanches, 0, 1000000, "50"));
  cl.blow_acceleration = rd.number_or("clogging", "blow_acceleration", cl.blow_acceleration, positive,
                                      "an upward acceleration in m/s^2 > 0", "100");
  cl.blow_duration = rd.number_or("clogging", "blow_duration", cl.blow_duration, positive, "a time in seconds > 0",
                                  "0.02");
  cl.vibrate_amplitude = rd.number_or("clogging", "vibrate_amplitude", cl.vibrate_amplitude, positive,
                                      "a displacement amplitude in m > 0", "0.001");
  cl.vibrate_frequency = rd.number_or("clogging", "vibrate_frequency", cl.vibrate_frequency, positive,
                                      "a frequency in Hz > 0", "30");
  cl.vibrate_duration = rd.number_or("clogging", "vibrate_duration", cl.vibrate_duration, positive,
                                     "a time in seconds > 0", "0.1");
  cl.kinetic_energy_threshold = rd.number_or(
      "clogging", "kinetic_energy_threshold", cl.kinetic_energy_threshold, [](double v) { return v >= 0.0 && v < 1.0; },
      "a fraction >= 0 and < 1 of the bed's M g d_eq below which its kinetic energy means a clog (0 = off)", "1e-4");

  auto& ol = c.outlet;
  ol.bins = static_cast<int>(rd.integer("outlet", "bins", ol.bins, 3, 200, "12"));
  ol.band = rd.number_or("outlet", "band", ol.band, [](double v) { return v > 0.0 && v <= 5.0; },
                         "a band height in units of d_eq in (0, 5]", "1.0");

  auto& o = c.output;
  o.dir = rd.text("output", "dir", o.dir);
  o.series_interval = rd.number_or("output", "series_interval", o.series_interval, positive, "a time in seconds > 0", "0.01");
  o.frame_interval = rd.number_or("output", "frame_interval", o.frame_interval, [](double v) { return v >= 0.0; },
                                  "a time in seconds >= 0 (0 = no frames)", "0.1");
  const std::string colour = rd.choice("output", "colour", "layer", {"layer", "speed", "species"});
  o.colour = colouring_named(colour);
  o.checkpoint_interval = rd.number_or("output", "checkpoint_interval", o.checkpoint_interval,
                                       [](double v) { return v >= 0.0; },
                                       "a simulated time in seconds >= 0 (0 = no checkpoints)", "1.0");
  o.checkpoint_wall_interval = rd.number_or("output", "checkpoint_wall_interval", o.checkpoint_wall_interval,
                                            [](double v) { return v >= 0.0; },
                                            "a wall-clock time in seconds >= 0 (0 = none)", "600.0");
  return c;
}

// The obstacle's keys: those of its shape, all needed, none of the other shape's, and the
// body clear of the walls and the orifice plane.
void check_obstacle(Reader& rd, const HopperCase& c) {
  const ObstacleDef& ob = c.obstacle;
  const bool disc = ob.shape == ObstacleShape::disc, segment = ob.shape == ObstacleShape::segment;
  const std::string shape = to_string(ob.shape);
  for (const auto& [key, used] : {std::pair{"diameter", disc}, {"length", segment}, {"height", disc || segment}}) {
    const bool given = rd.find("obstacle", key) != nullptr;
    if (given && !used)
      rd.error_near(std::string("obstacle.") + key, {{"obstacle", key}},
                    fmt::format("an obstacle of shape \"{}\" has no {}; expected {}", shape, key,
                                disc ? "diameter and height" : segment ? "length and height"
                                                                       : "shape = \"disc\" or \"segment\" first"));
    else if (!given && used)
      rd.error_near(std::string("obstacle.") + key, {{"obstacle", "shape"}},
                    fmt::format("an obstacle of shape \"{}\" needs obstacle.{}: expected it in [obstacle], for "
                                "example {} = {}",
                                shape, key, key, std::string(key) == "height" ? "0.04" : "0.03"));
  }
  if (!disc && !segment) return;
  const double half_size = 0.5 * (disc ? ob.diameter : ob.length);
  const char* size_key = disc ? "diameter" : "length";
  if (ob.diameter > 0.0 || ob.length > 0.0) {
    if (!(half_size < 0.5 * c.hopper.width))
      rd.error_near(std::string("obstacle.") + size_key, {{"obstacle", size_key}, {"hopper", "width"}},
                    fmt::format("obstacle {} {} m does not fit in the bin: expected {} < width = {} m", size_key,
                                2.0 * half_size, size_key, c.hopper.width));
    const double bottom = ob.height - (disc ? half_size : 0.0);
    if (ob.height > 0.0 && (!(bottom > 0.0) || !(ob.height < c.hopper.height)))
      rd.error_near("obstacle.height", {{"obstacle", "height"}, {"obstacle", size_key}, {"hopper", "height"}},
                    fmt::format("obstacle height {} m puts the body outside the bin: expected {} < height < "
                                "hopper.height = {} m",
                                ob.height, disc ? "diameter / 2" : "0", c.hopper.height));
  }
}

// The clogging keys: those of the chosen perturbation only, the number of avalanches only
// with a perturbation, and one name for the detect time.
void check_clogging(Reader& rd, const HopperCase& c) {
  const Unclog u = c.clogging.unclog;
  const std::string unclog = to_string(u);
  for (const auto& [key, used] : {std::pair{"avalanches", u != Unclog::none}, {"blow_acceleration", u == Unclog::blow},
                                  {"blow_duration", u == Unclog::blow}, {"vibrate_amplitude", u == Unclog::vibrate},
                                  {"vibrate_frequency", u == Unclog::vibrate}, {"vibrate_duration", u == Unclog::vibrate}})
    if (!used && rd.find("clogging", key) != nullptr)
      rd.error_near(std::string("clogging.") + key, {{"clogging", key}},
                    fmt::format("clogging.unclog = \"{}\" does not use {}; expected {}", unclog, key,
                                u == Unclog::none ? "unclog = \"blow\" or \"vibrate\" first"
                                : u == Unclog::blow ? "blow_acceleration and blow_duration"
                                                    : "vibrate_amplitude, vibrate_frequency and vibrate_duration"));
  if (rd.find("clogging", "detect_time") != nullptr && rd.find("hopper", "clog_time") != nullptr)
    rd.error_near("clogging.detect_time", {{"clogging", "detect_time"}},
                  "hopper.clog_time is given too, and both are the time without an exit that means a clog; expected "
                  "only one of them");
}

// The checks of one particle shape, of [particles] or of a [[species]] `sec`, against the
// cover or the spheropolygon core it will get.
void check_particle_shape(Reader& rd, const HopperCase& c, const ParticlesDef& p, const std::string& sec,
                          std::vector<CaseError>& errors) {
  const char* s = sec.c_str();
  const ShapeDef shape = case_shape(p);
  const ShapeProperties props = shape_properties(shape);
  const bool outline = !shape.outline.empty();
  // An outline too thin for an inward offset by `depth` (the cover's d_s/2, a core's rounding).
  const auto check_thickness = [&](double depth, const std::string& what, const std::string& advice) {
    const auto f = offset_fault(shape.outline, depth);
    if (!f) return;
    if (p.shape == ShapeKind::vertices) {
      // make_outline_shape keeps the given order unless it had to turn it counter-clockwise.
      const size_t n = shape.outline.size();
      const size_t given = polygon_area(p.vertices) < 0.0 ? n - 1 - f->vertex : f->vertex;
      outline_error(rd, p, Reader::path(sec, p.vertices_file.empty() ? "vertices" : "vertices_file"),
                    {given, fmt::format("{} for {}", f->what, what)}, advice);
    } else {
      rd.error_near(Reader::path(sec, "aspect_ratio"), {{s, "aspect_ratio"}, {"subspheres", "diameter"}},
                    fmt::format("the {} is too thin for {}; {}", shape_name(p), what, advice));
    }
  };
  if (c.particles.representation == Representation::spheropolygon) {
    // The [subspheres] table is ignored but for d_s, the rounding's default: the core
    // must exist, pi r^2 < A (a circle is a point core of radius d_eq / 2 whatever r).
    const double r = case_rounding(c);
    if (outline && shape.outline.size() > static_cast<size_t>(kMaxCoreVertices))
      rd.error_near("particles.representation", {{"particles", "representation"}},
                    fmt::format("the {} has more vertices than a spheropolygon core may have; expected at most {}: "
                                "simplify the outline or use representation = \"subspheres\"",
                                shape_name(p), kMaxCoreVertices));
    else if (outline)
      check_thickness(r, fmt::format("the spheropolygon rounding {} m", r), "; use a smaller particles.rounding");
    if (p.shape != ShapeKind::circle && !(M_PI * r * r < p.area))
      rd.error_near(
          "particles.rounding", {{"particles", "rounding"}, {"subspheres", "diameter"}, {s, "area"}},
          fmt::format("rounding {} m leaves no core: expected pi r^2 < A = {} m^2, so r < {:.4g} m; use a smaller "
                      "rounding, such as d_eq/16 = {:.3g} m",
                      r, p.area, std::sqrt(p.area / M_PI), props.equivalent_diameter / 16));
  }
  const double d_s = c.subspheres.diameter;
  const bool covered = c.particles.representation == Representation::subspheres;
  const std::initializer_list<std::pair<const char*, const char*>> ds_at = {
      {"subspheres", "diameter"}, {s, "area"}, {s, "sides"}};
  // A ring circle is covered like a polygon: its inscribed diameter is d_eq; a disc circle is
  // one disc of d_eq.
  const bool ring_or_polygon = p.shape != ShapeKind::circle || c.subspheres.circle == CircleCover::ring;
  const std::string particle = shape_name(p);
  if (covered && outline)
    check_thickness(0.5 * d_s, fmt::format("sub-spheres of d_s = {} m (the outline moved inward by d_s/2)", d_s),
                    fmt::format("; expected every part of the outline wider than d_s: use a smaller "
                                "subspheres.diameter, such as d_eq/8 = {:.3g} m, or a larger particles.area",
                                props.equivalent_diameter / 8));
  else if (covered && ring_or_polygon && d_s >= 2.0 * props.inradius)
    rd.error_near(
        "subspheres.diameter", ds_at,
        fmt::format("d_s = {} m is not smaller than the particle: expected d_s < {:.4g} m (the inscribed "
                    "diameter of the {} of area {} m^2); use a smaller diameter, such as d_eq/8 = {:.3g} m",
                    d_s, 2.0 * props.inradius, particle, p.area, props.equivalent_diameter / 8));
  // The decoration and the pour lattice are built while resolving: bound their sizes
  // first, so that an absurd value is an error and not an exhausted memory.
  constexpr double max_subspheres = 10000;
  if (covered && ring_or_polygon && errors.empty()) {
    const double max_spacing = c.subspheres.spacing * d_s;
    double per_particle = p.shape == ShapeKind::circle ? std::ceil(props.perimeter / max_spacing) + 1.0
                                                                 : p.sides * std::ceil(props.side / max_spacing);
    if (outline) {
      per_particle = 0.0;
      for (size_t k = 0; k < shape.outline.size(); ++k)
        per_particle += std::ceil(norm(shape.outline[(k + 1) % shape.outline.size()] - shape.outline[k]) / max_spacing);
    }
    if (per_particle > max_subspheres)
      rd.error_near(
          "subspheres.diameter", ds_at,
          fmt::format("d_s = {} m gives {:.3g} sub-spheres per {} of perimeter {:.4g} m; expected at most {}: "
                      "use a larger diameter, such as d_eq/8 = {:.3g} m",
                      d_s, per_particle, particle, props.perimeter, max_subspheres, props.equivalent_diameter / 8));
  }
}

// Checks between keys, and those that need the resolved case. An error is placed at the
// first of its keys that the file (or a --set) gives, so that a clash with a default
// still points at a line.
void check_consistency(Reader& rd, const HopperCase& c, std::vector<CaseError>& errors) {
  const auto& h = c.hopper;
  if (h.orifice >= h.width)
    rd.error_near(
        "hopper.orifice", {{"hopper", "orifice"}, {"hopper", "width"}},
        fmt::format("orifice {} m is not narrower than the bin: expected orifice < width = {} m; make orifice "
                    "smaller or width larger",
                    h.orifice, h.width));
  check_obstacle(rd, c);
  check_clogging(rd, c);
  check_species(rd, c);
  if (!errors.empty()) return;
  const HopperGeometry g(h);
  if (g.y_shoulder >= h.height)
    rd.error_near("hopper.height", {{"hopper", "height"}, {"hopper", "base_angle"}, {"hopper", "width"}},
                  fmt::format("the inclined walls reach y = {:.4f} m, above the bin height {} m at base angle {} deg; "
                              "expected height > {:.4f} m: raise height or lower base_angle",
                              g.y_shoulder, h.height, h.base_angle, g.y_shoulder));
  for (const auto& [sec, p] : shape_sections(c)) check_particle_shape(rd, c, p, sec, errors);
  const ShapeProperties props = shape_properties(case_shape(case_species(c).front().particles));
  const double spacing = 2.2 * props.circumradius;  // at most the pour lattice's spacing
  const double sites = (h.width / spacing + 1.0) * (h.height / spacing + 1.0);
  constexpr double max_sites = 1e7;
  if (sites > max_sites)
    rd.error_near("", {{"hopper", "width"}, {"hopper", "height"}, {"particles", "area"}},
                  fmt::format("a bin of {} m x {} m holds about {:.3g} sites for particles of area {} m^2; expected at "
                              "most {:.0e}: make the hopper smaller or the particles larger",
                              h.width, h.height, sites, props.area, max_sites));
  if (!errors.empty()) return;
  const ResolvedCase r = resolve(c);
  if (c.particles.count > r.capacity)
    rd.error_near(
        "particles.count", {{"particles", "count"}, {"hopper", "height"}},
        fmt::format("{} particles cannot fit in the hopper: expected at most {}, the pour lattice's sites below "
                    "height {} m; lower count or raise hopper.height",
                    c.particles.count, r.capacity, h.height));
  if (c.simulation.dt && *c.simulation.dt > r.limits.stability_limit)
    rd.error_near(
        "simulation.dt", {{"simulation", "dt"}},
        fmt::format("dt = {:.3g} s is above the stability limit: expected dt <= {:.3g} s, the bound of {} "
                    "(k_c = {:.4g} N/m); use dt = \"auto\" ({:.3g} s) or a value below the limit",
                    *c.simulation.dt, r.limits.stability_limit, r.limits.stability_mode, r.k_c, r.limits.dt));
  if (c.simulation.skin && *c.simulation.skin > 2.0 * r.largest_reach)
    rd.error_near("simulation.skin", {{"simulation", "skin"}},
                  fmt::format("skin = {:.3g} m is wider than the largest particle's bounding diameter {:.3g} m, "
                              "which would list pairs far apart; expected at most that, or \"auto\"",
                              *c.simulation.skin, 2.0 * r.largest_reach));
}

// Applies "a.b=value" to the table; the value is parsed as TOML, or taken as a bare string.
void apply_override(toml::table& root, const std::string& arg, std::map<std::string, std::string>& origin,
                    std::vector<CaseError>& errors) {
  const std::string where = "--set " + arg;
  const size_t eq = arg.find('=');
  const size_t dot = arg.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq) {
    errors.push_back({where, arg,
                      fmt::format("found \"{}\"; expected section.key=value, for example --set contact.friction=0.3",
                                  arg)});
    return;
  }
  const std::string section = arg.substr(0, dot), key = arg.substr(dot + 1, eq - dot - 1), value = arg.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, where);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};
  }
  if (!root.contains(section)) root.insert(section, toml::table{});
  toml::table* t = root[section].as_table();
  if (!t) {
    errors.push_back({where, section,
                      fmt::format("the case file gives {} as a value, not a section; expected [{}]: fix the case file",
                                  section, section)});
    return;
  }
  parsed["v"].visit([&](auto&& n) { t->insert_or_assign(key, n); });
  origin[section + "." + key] = where;
}

// The case as TOML with the overrides applied and a vertices file written out in place:
// everything needed to load the case again, for a run's case.toml.
std::string case_text(toml::table root, const HopperCase& d) {
  if (!d.particles.vertices_file.empty()) {
    toml::table& p = *root["particles"].as_table();
    p.erase("vertices_file");
    toml::array vertices;
    for (const Vec2 v : d.particles.vertices) vertices.push_back(toml::array{v.x, v.y});
    p.insert_or_assign("vertices", std::move(vertices));
  }
  std::ostringstream text;
  text << root << "\n";
  return text.str();
}

template <class... A>
void append_line(std::string& s, fmt::format_string<A...> f, A&&... a) {
  s += fmt::format(f, std::forward<A>(a)...);
  s += '\n';
}

}  // namespace

LoadedCase parse_case(const std::string& text, const std::string& source_name,
                      const std::vector<std::string>& overrides) {
  LoadedCase out;
  // TOML allows no control characters but tab and line ends, anywhere: one of them means
  // a binary file (or one saved as UTF-16), which the parser would describe obscurely.
  const auto bad = std::find_if(text.begin(), text.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return (u < 0x20 && u != '\t' && u != '\n' && u != '\r') || u == 0x7f;
  });
  if (bad != text.end()) {
    const auto line = 1 + std::count(text.begin(), bad, '\n');
    out.errors.push_back({fmt::format("{}:{}", source_name, line), "(file)",
                          fmt::format("found byte 0x{:02x}, which a TOML file cannot hold: expected a text case file, "
                                      "and this looks binary; check the path, or start from "
                                      "examples/hopper_hexagon.toml",
                                      static_cast<unsigned char>(*bad))});
    return out;
  }
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    std::string shown;  // the line the parser stopped on
    if (at.line > 0) {
      std::istringstream lines(text);
      for (uint32_t i = 0; i < at.line && std::getline(lines, shown); ++i) {
      }
      if (!shown.empty() && shown.back() == '\r') shown.pop_back();
      if (shown.size() > 60) shown = shown.substr(0, 57) + "...";
    }
    out.errors.push_back(
        {fmt::format("{}:{}", source_name, at.line), "(syntax)",
         fmt::format("{} (column {}{}); expected TOML such as key = value under a [section] line: fix this line or "
                     "the one before it, and see examples/hopper_hexagon.toml for the format",
                     e.description(), at.column, shown.empty() ? "" : fmt::format(" of `{}`", shown))});
    return out;
  }
  if (root.empty()) {
    out.errors.push_back({source_name, "(file)",
                          fmt::format("found no settings in {} bytes; expected a case file with [section] lines and "
                                      "keys: start from examples/hopper_hexagon.toml",
                                      text.size())});
    return out;
  }
  std::map<std::string, std::string> origin;
  for (const auto& o : overrides) apply_override(root, o, origin, out.errors);
  Reader rd(root, source_name, origin, out.errors);
  rd.unknown_keys();
  out.def = read_case(rd);
  if (out.errors.empty()) check_consistency(rd, out.def, out.errors);
  if (out.errors.empty()) {
    out.resolved = resolve(out.def);
    out.resolved.case_text = case_text(root, out.def);
  }
  return out;
}

LoadedCase load_case(const std::string& path, const std::vector<std::string>& overrides) {
  auto fail = [&](std::string message) {
    LoadedCase out;
    out.errors.push_back({path, "(file)", std::move(message)});
    return out;
  };
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found)
    return fail("no such file; expected the path of a case file: check the path (examples/ holds ready cases)");
  if (st.type() == fs::file_type::none)
    return fail(fmt::format("cannot be read ({}); expected a readable case file: check the path and its permissions",
                            ec.message()));
  if (fs::is_directory(st))
    return fail("is a directory; expected the path of a case file, such as examples/hopper_hexagon.toml");
  if (!fs::is_regular_file(st))
    return fail("is not a regular file; expected the path of a case file, such as examples/hopper_hexagon.toml");
  constexpr std::uintmax_t max_size = 1 << 20;
  if (const std::uintmax_t size = fs::file_size(path, ec); !ec && size > max_size)
    return fail(
        fmt::format("is {} bytes; expected a case file of at most {} bytes (a few kB is usual): check "
                    "the path",
                    size, max_size));
  std::ifstream in(path, std::ios::binary);
  std::string text;
  if (in) text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (!in.is_open() || in.bad())
    return fail(
        fmt::format("cannot be read ({}); expected a readable case file: check its permissions", std::strerror(errno)));
  return parse_case(text, path, overrides);
}

namespace {
std::string describe_cover(const CoverGeometry& g, double area) {
  const std::string size = fmt::format("cover envelope {:.6g} m^2 ({:+.1f} % of A), its d_eq {:.6g} m; union of the discs "
                                       "{:.6g} m^2 ({:+.1f} %)",
                                       g.envelope_area, 100.0 * (g.envelope_area / area - 1.0),
                                       g.envelope_equivalent_diameter, g.union_area, 100.0 * (g.union_area / area - 1.0));
  if (g.per_side == 0) return size + "; one disc, no groove";
  return size + fmt::format("; spacing {:.4f} d_s, groove angle {:.2f} deg", g.spacing_over_ds,
                            g.groove_angle * 180.0 / std::numbers::pi);
}
}  // namespace

std::string describe_resolved(const ResolvedCase& r) {
  const HopperCase& c = r.def;
  std::string s;
  append_line(s, "[simulation]");
  append_line(s, "seed = {}", c.simulation.seed);
  append_line(s, "dt = {:.6g}            # {}", r.dt, r.dt_reason);
  append_line(s, "end_time = {}", c.simulation.end_time);
  append_line(s, "threads = {}", c.simulation.threads);
  append_line(s, "skin = {:.6g}            # {}", r.skin, r.skin_reason);
  for (const SpeciesDef& sp : r.species) {
    if (c.species.empty()) break;
    append_line(s, "\n[[species]]");
    append_line(s, "name = \"{}\"          # {}", sp.name, shape_name(sp.particles));
    append_line(s, "area = {:.6g}", sp.particles.area);
    append_line(s, "density = {}", sp.particles.density);
    append_line(s, "friction = {}", sp.friction);
    append_line(s, "count = {}{}", sp.count, sp.fraction ? fmt::format("            # fraction {}", *sp.fraction) : "");
    append_line(s, "size_distribution = \"{}\"", to_string(sp.size_distribution));
    if (sp.size_distribution != SizeDistribution::none) append_line(s, "spread = {}", sp.spread);
  }
  append_line(s, "\n[particles]{}", c.species.empty() ? "" : "   # the shape below: the first species at its area");
  const ParticlesDef& p = r.species.empty() ? c.particles : r.species.front().particles;
  append_line(s, "shape = \"{}\"", to_string(p.shape));
  if (p.shape == ShapeKind::polygon) append_line(s, "sides = {}", p.sides);
  if (p.shape == ShapeKind::rectangle) append_line(s, "aspect_ratio = {}", p.aspect_ratio);
  if (p.shape == ShapeKind::vertices) {
    append_line(s, "vertices = [              # {}, scaled to the area about its centroid{}", shape_name(p),
                p.vertices_file.empty() ? "" : ", from " + p.vertices_file);
    for (Vec2 v : r.shape.outline) append_line(s, "  [{:.9g}, {:.9g}],", v.x, v.y);
    append_line(s, "]");
  }
  append_line(s, "area = {:.6g}", p.area);
  append_line(s, "count = {}            # the pour lattice holds {}", c.particles.count, r.capacity);
  append_line(s, "density = {}", p.density);
  append_line(s, "thickness = {:.6g}", c.particles.thickness);
  append_line(s, "# mass M = {:.6g} kg, moment of inertia I = {:.6g} kg m^2", r.mass, r.inertia);
  append_line(s, "# circumradius {:.6g} m, side {:.6g} m, perimeter {:.6g} m, d_eq {:.6g} m, D_h {:.6g} m, roundness {:.6f}",
       r.props.circumradius, r.props.side, r.props.perimeter, r.props.equivalent_diameter,
       r.props.hydraulic_diameter, r.props.roundness);
  const bool spheropolygon = c.particles.representation == Representation::spheropolygon;
  append_line(s, "representation = \"{}\"", to_string(c.particles.representation));
  if (spheropolygon) {
    append_line(s, "rounding = {:.6g}       # {}", r.spheropolygon.rounding,
                c.particles.shape == ShapeKind::circle ? "a circle: a point core of radius d_eq / 2"
                : c.particles.rounding ? "set in the case file"
                                       : "default: d_s / 2");
    if (r.spheropolygon.piece_count() > 1)
      append_line(s, "# concave core of {} vertices in {} convex pieces, reach {:.6g} m; dilated area = A",
                  r.spheropolygon.core.size(), r.spheropolygon.piece_count(), r.decoration.max_reach);
    else
      append_line(s, "# core of {} vertices, reach {:.6g} m; dilated area = A", r.spheropolygon.core.size(),
                  r.decoration.max_reach);
    append_line(s, "\n# [subspheres] is ignored under representation = \"spheropolygon\" (d_s = {:.6g} m sets only "
                   "the default rounding and the stiffness's overlap budget)",
                c.subspheres.diameter);
  } else {
    append_line(s, "\n[subspheres]");
    append_line(s, "model = \"{}\"", to_string(c.subspheres.model));
    append_line(s, "diameter = {:.6g}", c.subspheres.diameter);
    append_line(s, "placement = \"{}\"", to_string(c.subspheres.placement));
    append_line(s, "spacing = {}", c.subspheres.spacing);
    append_line(s, "circle = \"{}\"", to_string(c.subspheres.circle));
    if (c.subspheres.model == Model::siphpm) {
      const RestoringSpring& sp = r.species_springs.front();
      const std::string of = is_mixture(c) ? " of the first species" : "";
      append_line(s, "mass_fraction = {}      # sub-sphere mass m_p = {:.4g} kg{}", c.subspheres.mass_fraction, sp.m_p, of);
      append_line(s, "restoring_stiffness = {:.6g}     # {}", sp.k_r, r.k_r_reason);
      if (c.subspheres.restoring_damping || !is_mixture(c))
        append_line(s, "restoring_damping = {:.6g}     # {}", sp.eta_r, r.eta_r_reason);
      else
        append_line(s, "restoring_damping = \"auto\"     # {}, of each shape's m_p ({:.4g} N s/m{})", r.eta_r_reason,
                    sp.eta_r, of);
      append_line(s, "restoring_reaction = {}", r.siphpm.reaction);
      append_line(s, "restoring_integrator = \"{}\"   # restoring period {:.3g} s", to_string(r.siphpm.integrator),
                  r.limits.restoring_period);
    }
    append_line(s, "# {} sub-spheres per particle ({} {}), bounding radius {:.6g} m", r.decoration.subspheres.size(),
                r.decoration.per_side, r.shape.outline.empty() ? "per side" : "on the longest straight run",
                r.decoration.max_reach);
    append_line(s, "# {}", describe_cover(r.cover, r.props.area));
  }
  append_line(s, "\n[contact]");
  append_line(s, "stiffness = {:.6g}     # {}", r.k_c, r.k_c_reason);
  append_line(s, "restitution = {}      # damping ratio zeta = {:.6f} (no-tension law)", c.contact.restitution, r.zeta);
  append_line(s, "friction = {}", c.contact.friction);
  append_line(s, "wall_friction = {}", c.contact.wall_friction);
  append_line(s, "damping = \"{}\"{}", to_string(c.contact.damping),
              spheropolygon ? "   # ignored: a spheropolygon contact is always damped per host pair" : "");
  append_line(s, "\n[hopper]");
  append_line(s, "width = {}", c.hopper.width);
  append_line(s, "height = {}", c.hopper.height);
  append_line(s, "base_angle = {}", c.hopper.base_angle);
  append_line(s, "orifice = {}", c.hopper.orifice);
  append_line(s, "clog_time = {}{}", clog_detect_time(c), c.clogging.detect_time ? "   # clogging.detect_time" : "");
  if (c.clogging.kinetic_energy_threshold > 0.0)
    append_line(s, "# or a bed whose kinetic energy is below {} M g d_eq (clogging.kinetic_energy_threshold)",
                c.clogging.kinetic_energy_threshold);
  append_line(s, "refill = {}", c.hopper.refill);
  if (c.obstacle.shape != ObstacleShape::none) {
    append_line(s, "\n[obstacle]");
    append_line(s, "shape = \"{}\"", to_string(c.obstacle.shape));
    if (c.obstacle.shape == ObstacleShape::disc) append_line(s, "diameter = {}", c.obstacle.diameter);
    else append_line(s, "length = {}", c.obstacle.length);
    append_line(s, "height = {}", c.obstacle.height);
  }
  if (c.clogging.unclog != Unclog::none) {
    const CloggingDef& cl = c.clogging;
    append_line(s, "\n[clogging]");
    append_line(s, "unclog = \"{}\"", to_string(cl.unclog));
    append_line(s, "avalanches = {}{}", cl.avalanches, cl.avalanches == 0 ? "   # until end_time" : "");
    if (cl.unclog == Unclog::blow) {
      append_line(s, "blow_acceleration = {}", cl.blow_acceleration);
      append_line(s, "blow_duration = {}", cl.blow_duration);
    } else {
      append_line(s, "vibrate_amplitude = {}", cl.vibrate_amplitude);
      append_line(s, "vibrate_frequency = {}", cl.vibrate_frequency);
      append_line(s, "vibrate_duration = {}   # {} s of whole periods", cl.vibrate_duration, vibrate_time(cl));
    }
  }
  append_line(s, "# estimated settled bed height {:.4f} m (solid fraction {})", r.bed_height, assumed_solid_fraction);
  append_line(s, "\n[outlet]");
  append_line(s, "bins = {}", c.outlet.bins);
  append_line(s, "band = {}      # d_eq: |y| < {:.4g} m about the orifice plane", c.outlet.band,
              0.5 * c.outlet.band * r.props.equivalent_diameter);
  append_line(s, "\n[output]");
  append_line(s, "dir = \"{}\"", c.output.dir);
  append_line(s, "series_interval = {}", c.output.series_interval);
  append_line(s, "frame_interval = {}", c.output.frame_interval);
  append_line(s, "colour = \"{}\"", to_string(c.output.colour));
  append_line(s, "checkpoint_interval = {}", c.output.checkpoint_interval);
  append_line(s, "checkpoint_wall_interval = {}", c.output.checkpoint_wall_interval);
  return s;
}

}  // namespace sipdem
