#pragma once
// A study is a set of ordinary hopper runs (cases) spanning shapes, base angles,
// orifice widths and seeds (and, for the fidelity study, model configurations). This file turns a preset plus the user's options into
// resolved settings, checks them, and lists the cases with the overrides of each.
// Plain data and functions: nothing here runs a case or touches the file system.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sipdem::study {

enum class StudyKind { roundness, beverloo, fidelity, clogging, profiles };
std::string to_string(StudyKind k);

// sides of a shape that is not a regular polygon or the circle (a rectangle, an outline).
constexpr int not_regular = -1;

// A shape of a study: its name (in case names and tables), its number of sides (0 is the
// circle, not_regular for other shapes) and the case keys that make its particle.
struct StudyShape {
  std::string name;
  int sides = 0;
  std::vector<std::string> sets;  // "section.key=value"
};
// sides as a table cell: empty for not_regular.
std::string sides_cell(int sides);
// triangle ... decagon, circle: the paper's series, in order of increasing roundness.
const std::vector<StudyShape>& roundness_shapes();
// A --shapes item: a name of roundness_shapes(), "cross" (the plus sign of
// examples/hopper_cross.toml), "rectangle:<aspect ratio>" or the path of
// a vertices file ("*.csv", one x,y per line; named by its stem). Empty if it is none of
// these; an aspect ratio below 1 is refused here, the file itself by the case reader.
std::optional<StudyShape> find_shape(std::string_view item);

// A model configuration of the fidelity study: a name and the case keys that select it.
// Each removes one more artefact of the paper's sub-sphere cover than the one before.
struct StudyConfiguration {
  std::string name;
  std::string removes;            // what it removes against the previous configuration
  std::vector<std::string> sets;  // "section.key=value"
};
// paper, paper-rigid, fair, spheropolygon: in this order, each step removes one artefact.
const std::vector<StudyConfiguration>& fidelity_configurations();
std::optional<StudyConfiguration> find_configuration(std::string_view name);

struct StudySettings {
  StudyKind kind = StudyKind::roundness;
  std::string preset;
  std::vector<std::string> shapes;   // find_shape() items; vertices files by absolute path
  std::vector<double> base_angles;   // degrees from the horizontal
  std::vector<double> orifices;      // m
  int repeats = 1;                   // seeds 1..repeats per (shape, angle, orifice)
  int count = 300;                   // particles per case
  std::string model = "rigid";       // subspheres.model; empty for fidelity (each configuration sets it)
  std::vector<std::string> configurations;  // fidelity only: names from fidelity_configurations()
  std::vector<std::string> sets;     // further case overrides, "section.key=value"
  int avalanches = 0;                // clogging only: clogging.avalanches of each case
  double end_time = 0.0;             // profiles only: simulation.end_time of each case, s
  bool operator==(const StudySettings&) const = default;
};

// The clogging silo of examples/silo_clogging.toml, every key but those a case sets: a
// flat-bottomed silo 0.05 m x 0.25 m, refilled, each clog (no exit for 0.2 s) broken by a blow.
const std::vector<std::string>& clogging_silo_sets();
// d_eq of the silos' grains (area 6.5e-6 m^2, the default particle), m: the unit of the
// clogging and profiles presets' widths.
double silo_equivalent_diameter();

// The flat-bottomed silo of the Beverloo study (base angle 0): as wide as 0.1 m or 2.5
// times the widest orifice, whichever is wider, and a clog time of 0.5 s, so that a case
// ends soon after the flow stops on its residual heap.
std::vector<std::string> beverloo_flat_silo_sets(const std::vector<double>& orifices);
// Its particle count: the study's, raised where needed to a bed twice the widest orifice
// high (a lower bed's rate depends on its height).
int beverloo_flat_silo_count(const std::vector<double>& orifices, int count);

// The refilled flat silo of the profiles study: discs of the default area, a bin whose
// refill supply (hopper.refill, docs/case-file.md) is twice the Beverloo outflow of the
// widest orifice (C = 1, k = 1.5, solid fraction 0.85), so the bed stays steady, and at
// least 4 orifices wide; refilled, a case runs to its end_time.
std::vector<std::string> profiles_silo_sets(const std::vector<double>& orifices);
// The width of that bin, m.
double profiles_silo_width(double widest_orifice);

// The preset names, and a preset's settings; empty if the name is unknown.
const std::vector<std::string>& preset_names();
std::optional<StudySettings> preset_settings(StudyKind kind, std::string_view preset);

// Everything wrong with the settings, one message per problem, each naming the option
// and what is expected. Empty means valid.
std::vector<std::string> validate(const StudySettings& s);

struct StudyCase {
  // "[<configuration>/]<shape>_a<angle>[_D<orifice mm>]_s<seed>", a directory path
  std::string name;
  std::string configuration;  // fidelity only
  std::string shape;
  int sides = 0;  // as StudyShape
  double base_angle = 0.0;
  double orifice = 0.0;
  int seed = 1;
  std::vector<std::string> sets;  // the case's overrides, "section.key=value", study's own first
};

// Every (shape, base angle, orifice, seed) of a valid study, in a fixed order.
std::vector<StudyCase> study_cases(const StudySettings& s);

// The probe of the fidelity study: `sipdem probe` once per (configuration, shape), on
// the particle and contact keys of that configuration's cases.
struct StudyProbe {
  std::string name;  // "<configuration>/<shape>", the path of its JSON under probe/
  std::string configuration, shape;
  int sides = 0;
  std::vector<std::string> sets;
};
// Empty unless the study is a fidelity study.
std::vector<StudyProbe> study_probes(const StudySettings& s);

// The case file every case starts from: all keys at their defaults, the case's own
// values come as --set overrides (study_case.sets), so `sipdem run` reads them exactly as
// it reads a user's --set.
std::string base_case_text();

// study.toml: the resolved settings, and reading them back. The reader returns the
// settings or the messages (file and key) of what is wrong.
std::string study_file_text(const StudySettings& s);
struct StudyFileRead {
  StudySettings settings;
  std::vector<std::string> errors;
};
StudyFileRead parse_study_file(const std::string& text, const std::string& source_name);

}  // namespace sipdem::study
