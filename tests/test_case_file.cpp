// Bad input: every malformed case is refused with exit code 2 and one message naming the
// file, line and key, what was found and expected, and what to do; nothing is written.
// Two levels: the library (parse_case / load_case) and the sipdem program itself.
#include <cairo.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sipdem/io/case_file.hpp"
#include "sipdem/io/checkpoint.hpp"

namespace {

namespace fs = std::filesystem;
using sipdem::CaseError;
using sipdem::LoadedCase;
using sipdem::parse_case;

const std::string example_path = std::string(SIPDEM_EXAMPLES_DIR) + "/hopper_hexagon.toml";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string all_errors(const LoadedCase& c) {
  std::string s;
  for (const CaseError& e : c.errors) s += e.text() + "\n";
  return s;
}

// One malformed class: a small case text (every key it leaves out takes its default, so
// each row is otherwise valid), the key the first error names and the line it gives
// (0: the file as a whole, no line), and a piece of the "what was expected" part.
struct BadCase {
  const char* name;
  std::string text;
  const char* key;
  int line;
  const char* expected;
};

const std::vector<BadCase>& bad_cases() {
  static const std::vector<BadCase> rows = {
      // Unknown names: the message suggests the near key, or the section a key belongs in.
      {"unknown_key", "[contact]\nrestitution = 0.5\nfrction = 0.3\n", "contact.frction", 3, "did you mean friction?"},
      {"unknown_key_far", "[hopper]\nwidth = 0.2\nlength = 1.0\n", "hopper.length", 3, "keys of [hopper]: width"},
      {"unknown_section", "[simulation]\nseed = 1\n\n[hoper]\nwidth = 0.2\n", "hoper", 4, "did you mean hopper?"},
      {"unknown_subtable", "[hopper.extra]\nx = 1\n", "hopper.extra", 1, "keys of [hopper]"},
      {"key_in_wrong_section", "[hopper]\nfriction = 0.3\n", "hopper.friction", 2, "belongs in [contact]"},
      {"key_above_sections", "dt = 1e-5\n[particles]\nsides = 6\n", "dt", 1, "belongs in [simulation]"},
      {"section_as_value", "hopper = 0.2\n", "hopper", 1, "expected a section: write [hopper]"},
      // Wrong types.
      {"string_for_number", "[particles]\narea = \"big\"\n", "particles.area", 2, "expected an area in m^2 > 0"},
      {"bool_for_number", "[contact]\n\nfriction = true\n", "contact.friction", 3, "expected a friction coefficient"},
      {"float_for_integer", "[particles]\nsides = 6.0\n", "particles.sides", 2, "expected a whole number from 3 to 64"},
      {"float_for_count", "[particles]\ncount = 2e3\n", "particles.count", 2, "expected a whole number"},
      {"string_for_integer", "[simulation]\nseed = \"one\"\n", "simulation.seed", 2, "expected a whole number"},
      {"bad_auto_word", "[simulation]\ndt = \"fast\"\n", "simulation.dt", 2, "or \"auto\""},
      {"bad_choice", "[particles]\nshape = \"square\"\n", "particles.shape", 2,
       "expected one of \"polygon\", \"circle\""},
      {"bad_placement", "[subspheres]\nplacement = \"shrunk\"\n", "subspheres.placement", 2,
       "expected one of \"on_border\", \"inset\", \"equal_area\""},
      {"bad_circle_cover", "[subspheres]\n\ncircle = \"rings\"\n", "subspheres.circle", 3,
       "expected one of \"disc\", \"ring\""},
      {"number_for_circle_cover", "[subspheres]\ncircle = 1\n", "subspheres.circle", 2, "expected one of"},
      {"number_for_string", "[output]\ndir = 5\n", "output.dir", 2, "expected a non-empty string"},
      {"empty_string", "[output]\ndir = \"\"\n", "output.dir", 2, "expected a non-empty string"},
      // Out of range.
      {"sides_below_3", "[particles]\nsides = 2\n", "particles.sides", 2, "from 3 to 64"},
      {"sides_above_64", "[particles]\nsides = 65\n", "particles.sides", 2, "from 3 to 64"},
      {"count_zero", "[particles]\ncount = 0\n", "particles.count", 2, "a whole number from 1"},
      {"area_zero", "[particles]\narea = 0\n", "particles.area", 2, "> 0"},
      {"area_nan", "[particles]\narea = nan\n", "particles.area", 2, "> 0"},
      {"density_negative", "[particles]\ndensity = -2500.0\n", "particles.density", 2, "> 0"},
      {"thickness_zero", "[particles]\nthickness = 0.0\n", "particles.thickness", 2, "> 0"},
      {"diameter_negative", "[subspheres]\ndiameter = -3.6e-4\n", "subspheres.diameter", 2, "> 0"},
      {"width_zero", "[hopper]\nwidth = 0.0\n", "hopper.width", 2, "> 0"},
      {"height_negative", "[hopper]\nheight = -0.65\n", "hopper.height", 2, "> 0"},
      {"orifice_zero", "[hopper]\norifice = 0\n", "hopper.orifice", 2, "> 0"},
      {"end_time_zero", "[simulation]\nend_time = 0.0\n", "simulation.end_time", 2, "> 0"},
      {"dt_negative", "[simulation]\ndt = -1e-6\n", "simulation.dt", 2, "> 0"},
      {"skin_zero", "[simulation]\nskin = 0.0\n", "simulation.skin", 2, "a neighbour skin in m > 0"},
      {"skin_word", "[simulation]\nskin = \"wide\"\n", "simulation.skin", 2, "or \"auto\""},
      {"stiffness_zero", "[contact]\nstiffness = 0\n", "contact.stiffness", 2, "> 0"},
      {"restitution_zero", "[contact]\nrestitution = 0.0\n", "contact.restitution", 2, "in (0, 1]"},
      {"restitution_above_1", "[contact]\nrestitution = 1.5\n", "contact.restitution", 2, "in (0, 1]"},
      {"friction_negative", "[contact]\nfriction = -0.1\n", "contact.friction", 2, ">= 0"},
      {"wall_friction_negative", "[contact]\nwall_friction = -1\n", "contact.wall_friction", 2, ">= 0"},
      {"base_angle_90", "[hopper]\nbase_angle = 90\n", "hopper.base_angle", 2, "from 0 (a flat-bottomed silo) to below 90"},
      {"base_angle_negative", "[hopper]\nbase_angle = -30.0\n", "hopper.base_angle", 2, "from 0 (a flat-bottomed silo)"},
      {"refill_not_a_flag", "[hopper]\nrefill = 1\n", "hopper.refill", 2, "expected true or false"},
      {"unclog_unknown", "[clogging]\nunclog = \"shake\"\n", "clogging.unclog", 2, "\"blow\""},
      {"detect_time_zero", "[clogging]\ndetect_time = 0\n", "clogging.detect_time", 2, "a time in seconds > 0"},
      {"detect_time_and_clog_time", "[hopper]\nclog_time = 1.0\n[clogging]\ndetect_time = 0.5\n",
       "clogging.detect_time", 4, "expected only one of them"},
      {"avalanches_negative", "[clogging]\nunclog = \"blow\"\navalanches = -1\n", "clogging.avalanches", 3,
       "a whole number from 0"},
      {"avalanches_without_unclog", "[clogging]\navalanches = 10\n", "clogging.avalanches", 2,
       "expected unclog = \"blow\" or \"vibrate\" first"},
      {"blow_acceleration_zero", "[clogging]\nunclog = \"blow\"\nblow_acceleration = 0\n",
       "clogging.blow_acceleration", 3, "an upward acceleration in m/s^2 > 0"},
      {"blow_duration_string", "[clogging]\nunclog = \"blow\"\nblow_duration = \"short\"\n",
       "clogging.blow_duration", 3, "a time in seconds > 0"},
      {"blow_key_when_vibrating", "[clogging]\nunclog = \"vibrate\"\nblow_duration = 0.02\n",
       "clogging.blow_duration", 3, "does not use blow_duration; expected vibrate_amplitude"},
      {"vibrate_amplitude_negative", "[clogging]\nunclog = \"vibrate\"\nvibrate_amplitude = -0.001\n",
       "clogging.vibrate_amplitude", 3, "a displacement amplitude in m > 0"},
      {"vibrate_frequency_zero", "[clogging]\nunclog = \"vibrate\"\nvibrate_frequency = 0\n",
       "clogging.vibrate_frequency", 3, "a frequency in Hz > 0"},
      {"vibrate_duration_zero", "[clogging]\nunclog = \"vibrate\"\nvibrate_duration = 0\n",
       "clogging.vibrate_duration", 3, "a time in seconds > 0"},
      {"kinetic_energy_threshold_negative", "[clogging]\nkinetic_energy_threshold = -1e-4\n",
       "clogging.kinetic_energy_threshold", 2, "a fraction >= 0 and < 1"},
      {"kinetic_energy_threshold_one", "[clogging]\nkinetic_energy_threshold = 1.0\n",
       "clogging.kinetic_energy_threshold", 2, "a fraction >= 0 and < 1"},
      {"kinetic_energy_threshold_string", "[clogging]\nkinetic_energy_threshold = \"low\"\n",
       "clogging.kinetic_energy_threshold", 2, "a fraction >= 0 and < 1"},
      {"vibrate_key_when_blowing", "[clogging]\nunclog = \"blow\"\nvibrate_frequency = 30\n",
       "clogging.vibrate_frequency", 3, "does not use vibrate_frequency; expected blow_acceleration"},
      {"outlet_bins_too_few", "[outlet]\nbins = 2\n", "outlet.bins", 2, "expected a whole number from 3 to 200"},
      {"outlet_bins_float", "[outlet]\n\nbins = 12.5\n", "outlet.bins", 3, "expected a whole number from 3 to 200"},
      {"outlet_band_zero", "[outlet]\nband = 0\n", "outlet.band", 2, "expected a band height in units of d_eq in (0, 5]"},
      {"outlet_band_too_high", "[outlet]\nband = 5.5\n", "outlet.band", 2, "in units of d_eq in (0, 5]"},
      {"outlet_band_string", "[outlet]\nband = \"thin\"\n", "outlet.band", 2, "expected a band height"},
      {"outlet_unknown_key", "[outlet]\nbin = 12\n", "outlet.bin", 2, "did you mean bins?"},
      {"obstacle_bad_shape", "[obstacle]\nshape = \"square\"\n", "obstacle.shape", 2,
       "expected one of \"none\", \"disc\", \"segment\""},
      {"obstacle_diameter_zero", "[obstacle]\nshape = \"disc\"\ndiameter = 0\nheight = 0.04\n", "obstacle.diameter", 3,
       "expected a disc diameter in m > 0"},
      {"obstacle_length_string", "[obstacle]\nshape = \"segment\"\nlength = \"long\"\nheight = 0.04\n",
       "obstacle.length", 3, "expected a segment length in m > 0"},
      {"obstacle_height_negative", "[obstacle]\nshape = \"disc\"\ndiameter = 0.02\nheight = -0.04\n",
       "obstacle.height", 4, "expected the height in m > 0"},
      {"obstacle_disc_without_diameter", "[obstacle]\nshape = \"disc\"\nheight = 0.04\n", "obstacle.diameter", 2,
       "needs obstacle.diameter"},
      {"obstacle_without_height", "[obstacle]\nshape = \"segment\"\nlength = 0.03\n", "obstacle.height", 2,
       "needs obstacle.height"},
      {"obstacle_disc_with_length", "[obstacle]\nshape = \"disc\"\ndiameter = 0.02\nlength = 0.03\nheight = 0.04\n",
       "obstacle.length", 4, "has no length; expected diameter and height"},
      {"obstacle_keys_without_shape", "[obstacle]\nheight = 0.04\n", "obstacle.height", 2,
       "expected shape = \"disc\" or \"segment\""},
      {"obstacle_wider_than_bin", "[obstacle]\nshape = \"segment\"\nlength = 0.3\nheight = 0.04\n",
       "obstacle.length", 3, "expected length < width = 0.2 m"},
      {"obstacle_disc_below_orifice", "[obstacle]\nshape = \"disc\"\ndiameter = 0.04\nheight = 0.01\n",
       "obstacle.height", 4, "expected diameter / 2 < height < hopper.height"},
      {"threads_negative", "[simulation]\nthreads = -1\n", "simulation.threads", 2, "a whole number from 0"},
      {"frame_interval_negative", "[output]\nframe_interval = -0.1\n", "output.frame_interval", 2, ">= 0"},
      // Inconsistent values (checks between keys).
      {"orifice_wider_than_bin", "[hopper]\nwidth = 0.2\norifice = 0.3\n", "hopper.orifice", 3,
       "expected orifice < width"},
      {"orifice_equal_to_bin", "[hopper]\nwidth = 0.05\norifice = 0.05\n", "hopper.orifice", 3,
       "expected orifice < width"},
      {"bin_narrower_than_default_orifice", "[hopper]\nwidth = 0.02\n", "hopper.orifice", 2,
       "expected orifice < width"},
      {"walls_above_bin", "[hopper]\nheight = 0.65\nbase_angle = 89.0\n", "hopper.height", 2, "expected height >"},
      {"subsphere_not_smaller", "[subspheres]\ndiameter = 3.0e-3\n", "subspheres.diameter", 2, "expected d_s <"},
      {"particle_smaller_than_subsphere", "[particles]\nsides = 3\narea = 1e-7\n", "subspheres.diameter", 3,
       "expected d_s <"},
      {"ring_subsphere_not_smaller", "[particles]\nshape = \"circle\"\n[subspheres]\ncircle = \"ring\"\ndiameter = 3.0e-3\n",
       "subspheres.diameter", 5, "expected d_s < 0.002877 m (the inscribed diameter of the circle"},
      {"subspheres_too_many", "[subspheres]\ndiameter = 1e-9\n", "subspheres.diameter", 2, "expected at most 10000"},
      {"hopper_too_large", "[hopper]\nwidth = 100.0\nheight = 500.0\n", "hopper.width", 2, "expected at most"},
      {"count_cannot_fit", "[particles]\ncount = 1000000\n", "particles.count", 2, "cannot fit"},
      {"dt_above_stability", "[simulation]\ndt = 1e-2\n[contact]\nstiffness = 4000.0\n", "simulation.dt", 2,
       "stability limit: expected dt <="},
      {"skin_wider_than_a_particle", "[simulation]\nskin = 0.01\n", "simulation.skin", 2,
       "wider than the largest particle's bounding diameter"},
      // [[species]]: every key of a species table, and the rules between them.
      {"species_unknown_key", "[[species]]\nfraction = 1.0\nsidez = 6\n", "species[1].sidez", 3, "did you mean sides?"},
      {"species_not_tables", "species = 3\n", "species", 1, "expected [[species]] tables"},
      {"species_shape_key_in_particles", "[particles]\nsides = 6\n[[species]]\nfraction = 1.0\n", "particles.sides", 2,
       "expected sides in each [[species]] table"},
      {"species_name_not_a_word", "[[species]]\nname = \"big one\"\nfraction = 1.0\n", "species[1].name", 2,
       "expected letters, digits and _ only"},
      {"species_name_twice", "[[species]]\nname = \"a\"\nfraction = 0.5\n[[species]]\nname = \"a\"\nfraction = 0.5\n",
       "species[2].name", 5, "expected a name of its own"},
      {"species_bad_shape", "[[species]]\nfraction = 1.0\nshape = \"blob\"\n", "species[1].shape", 3, "expected one of"},
      {"species_sides_below_3", "[[species]]\nfraction = 1.0\nsides = 2\n", "species[1].sides", 3, "from 3 to 64"},
      {"species_aspect_ratio_below_1", "[[species]]\nfraction = 1.0\nshape = \"rectangle\"\naspect_ratio = 0.5\n",
       "species[1].aspect_ratio", 4, "long side over short side >= 1"},
      {"species_vertex_not_a_pair", "[[species]]\nfraction = 1.0\nshape = \"vertices\"\nvertices = [[0, 0], [1, 0], [1]]\n",
       "species[1].vertices", 4, "expected [x, y], two numbers"},
      {"species_vertices_file_missing", "[[species]]\nfraction = 1.0\nshape = \"vertices\"\nvertices_file = \"no.csv\"\n",
       "species[1].vertices_file", 4, "expected a text file"},
      {"species_area_negative", "[[species]]\nfraction = 1.0\narea = -1e-6\n", "species[1].area", 3, "an area in m^2 > 0"},
      {"species_density_zero", "[[species]]\nfraction = 1.0\ndensity = 0.0\n", "species[1].density", 3, "a density"},
      {"species_friction_negative", "[[species]]\nfraction = 1.0\nfriction = -0.1\n", "species[1].friction", 3,
       "a friction coefficient >= 0"},
      {"species_fraction_zero", "[[species]]\nfraction = 0.0\n", "species[1].fraction", 2, "in (0, 1]"},
      {"species_count_zero", "[[species]]\ncount = 0\n", "species[1].count", 2, "from 1 to"},
      {"species_fraction_and_count", "[[species]]\nfraction = 1.0\ncount = 10\n", "species[1].count", 3,
       "expected one of them"},
      {"species_without_share", "[[species]]\nshape = \"circle\"\n", "species[1].fraction", 1,
       "expected fraction = 0.5 (by number) or count = 1000"},
      {"species_mixed_shares", "[[species]]\nfraction = 0.5\n[[species]]\ncount = 10\n", "species[2].count", 4,
       "expected every species to give a fraction"},
      {"species_fractions_not_one", "[[species]]\nfraction = 0.5\n[[species]]\nfraction = 0.4\n", "species[2].fraction", 4,
       "expected them to sum to 1"},
      {"species_counts_not_the_total", "[particles]\ncount = 100\n[[species]]\ncount = 10\n[[species]]\ncount = 20\n",
       "particles.count", 2, "expected them equal"},
      {"species_bad_distribution", "[[species]]\nfraction = 1.0\nsize_distribution = \"gaussian\"\n",
       "species[1].size_distribution", 3, "expected one of \"none\", \"uniform\", \"lognormal\""},
      {"species_spread_without_distribution", "[[species]]\nfraction = 1.0\nspread = 0.1\n", "species[1].spread", 3,
       "expected size_distribution = \"uniform\" or \"lognormal\""},
      {"species_distribution_without_spread", "[[species]]\nfraction = 1.0\nsize_distribution = \"lognormal\"\n",
       "species[1].size_distribution", 3, "expected spread = 0.1"},
      {"species_spread_too_large", "[[species]]\nfraction = 1.0\nsize_distribution = \"uniform\"\nspread = 0.6\n",
       "species[1].spread", 4, "in (0, 0.5]"},
      {"species_small_grain_below_subsphere", "[[species]]\nfraction = 1.0\narea = 1e-7\nsides = 3\n", "subspheres.diameter", 3,
       "expected d_s <"},
      // Syntax errors, with the line the parser stopped on.
      {"syntax_missing_equals", "[hopper]\nwidth = 0.2\nheight 0.65\n", "(syntax)", 3, "expected '='"},
      {"syntax_duplicate_key", "[hopper]\nwidth = 0.2\nwidth = 0.3\n", "(syntax)", 3, "width"},
      {"syntax_duplicate_section", "[hopper]\nwidth = 0.2\n[contact]\n[hopper]\nheight = 1.0\n", "(syntax)", 4,
       "hopper"},
      {"syntax_unclosed_string", "[output]\n\ndir = \"out/x\n", "(syntax)", 3, "string"},
      {"syntax_unclosed_header", "[simulation]\nseed = 1\n[particles\nsides = 6\n", "(syntax)", 3, "key = value"},
      {"syntax_bare_word", "[particles]\nshape = polygon\n", "(syntax)", 2, "key = value"},
      // Not case files at all.
      {"empty_file", "", "(file)", 0, "found no settings in 0 bytes"},
      {"comments_only", "# a case file\n\n# with nothing in it\n", "(file)", 0, "found no settings"},
      {"binary_elf", std::string("\x7f\x45LF\x02\x01\x01\0\0\0\0\0", 12), "(file)", 1, "expected a text case file"},
      {"binary_after_text", std::string("[hopper]\nwidth = 0.2\n\x01\x02\x03", 24), "(file)", 3,
       "expected a text case file"},
      {"utf16_text", std::string("\xff\xfe[\0h\0o\0p\0p\0e\0r\0]\0", 18), "(file)", 1, "expected a text case file"},
  };
  return rows;
}

std::string row_name(const testing::TestParamInfo<BadCase>& info) { return info.param.name; }
void PrintTo(const BadCase& row, std::ostream* os) { *os << row.name; }

// --- library level -----------------------------------------------------------------------

class CaseFileBadInput : public testing::TestWithParam<BadCase> {};

TEST_P(CaseFileBadInput, RefusedWithKeyLineAndExpectation) {
  const BadCase& row = GetParam();
  const LoadedCase c = parse_case(row.text, "case.toml");
  ASSERT_FALSE(c.ok()) << "accepted:\n" << row.text;
  const CaseError& e = c.errors.front();
  SCOPED_TRACE(e.text());
  EXPECT_EQ(e.key, row.key);
  EXPECT_EQ(e.where, row.line > 0 ? "case.toml:" + std::to_string(row.line) : std::string("case.toml"));
  EXPECT_NE(e.message.find(row.expected), std::string::npos) << "the message lacks: " << row.expected;
  EXPECT_NE(e.message.find("expected"), std::string::npos) << "the message does not say what was expected";
  EXPECT_EQ(e.text(), e.where + ": " + e.key + ": " + e.message);
  EXPECT_EQ(e.text().find('\n'), std::string::npos) << "one line per error";
}

INSTANTIATE_TEST_SUITE_P(CaseFile, CaseFileBadInput, testing::ValuesIn(bad_cases()), row_name);

// The same classes inside the full example case: one key changed, the rest valid.
TEST(CaseFile, ExampleParsesCleanly) {
  const LoadedCase c = parse_case(read_text(example_path), "case.toml");
  ASSERT_TRUE(c.ok()) << all_errors(c);
  EXPECT_EQ(c.def.particles.sides, 6);
  EXPECT_GT(c.resolved.dt, 0.0);
  EXPECT_GE(c.resolved.capacity, c.def.particles.count);
}

// A run's case.toml (the case text with the overrides applied and the vertices file
// written in) loads to the same case: the same fingerprint, so a checkpoint accepts it.
TEST(CaseFile, CaseTextLoadsToTheSameCase) {
  const LoadedCase c = sipdem::load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/hopper_grain.toml",
                                         {"particles.count=300", "contact.friction=0.3"});
  ASSERT_TRUE(c.ok()) << all_errors(c);
  EXPECT_EQ(c.resolved.case_text.find("vertices_file"), std::string::npos);
  const LoadedCase again = parse_case(c.resolved.case_text, "case.toml");
  ASSERT_TRUE(again.ok()) << all_errors(again);
  EXPECT_EQ(again.def.particles.count, 300);
  EXPECT_EQ(again.def.contact.friction, 0.3);
  EXPECT_EQ(sipdem::case_fingerprint(again.resolved), sipdem::case_fingerprint(c.resolved));
  EXPECT_EQ(again.resolved.case_text, c.resolved.case_text);
}

TEST(CaseFile, LoadCaseReadsTheExample) {
  const LoadedCase c = sipdem::load_case(example_path);
  EXPECT_TRUE(c.ok()) << all_errors(c);
}

TEST(CaseFile, ErrorInsideExampleNamesItsLine) {
  const std::string text = read_text(example_path);
  std::istringstream in(text);
  std::string line, edited;
  int n = 0, friction_line = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.rfind("friction =", 0) == 0) {
      friction_line = n;
      line = "friction = -0.5";
    }
    edited += line + "\n";
  }
  ASSERT_GT(friction_line, 0) << "the example has no friction line";
  const LoadedCase c = parse_case(edited, "case.toml");
  ASSERT_EQ(c.errors.size(), 1u) << all_errors(c);
  EXPECT_EQ(c.errors[0].where, "case.toml:" + std::to_string(friction_line));
  EXPECT_EQ(c.errors[0].key, "contact.friction");
  EXPECT_NE(c.errors[0].message.find("-0.5"), std::string::npos) << "the message names what was found";
  EXPECT_NE(c.errors[0].message.find("friction = 0.5"), std::string::npos) << "the message gives an example";
}

TEST(CaseFile, EveryIndependentErrorIsReported) {
  const LoadedCase c = parse_case("[particles]\nsides = 2\n[contact]\nfriction = -1\nbogus = 1\n", "case.toml");
  ASSERT_EQ(c.errors.size(), 3u) << all_errors(c);
  std::string keys;
  for (const auto& e : c.errors) keys += e.key + " ";
  EXPECT_NE(keys.find("particles.sides"), std::string::npos);
  EXPECT_NE(keys.find("contact.friction"), std::string::npos);
  EXPECT_NE(keys.find("contact.bogus"), std::string::npos);
}

TEST(CaseFile, MessageShowsTheValueFound) {
  const LoadedCase c = parse_case("[particles]\nsides = 6.0\n", "case.toml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.errors[0].message.find("found 6.0"), std::string::npos) << c.errors[0].text();
  const LoadedCase d = parse_case("[hopper]\norifice = 0.3\n", "case.toml");
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.errors[0].message.find("0.3"), std::string::npos) << d.errors[0].text();
  EXPECT_NE(d.errors[0].message.find("0.2"), std::string::npos) << d.errors[0].text();
}

TEST(CaseFile, SyntaxErrorQuotesTheLine) {
  const LoadedCase c = parse_case("[hopper]\nwidth = 0.2\nheight 0.65\n", "case.toml");
  ASSERT_EQ(c.errors.size(), 1u);
  EXPECT_NE(c.errors[0].message.find("height 0.65"), std::string::npos) << c.errors[0].text();
  EXPECT_NE(c.errors[0].message.find("examples/hopper_hexagon.toml"), std::string::npos);
}

TEST(CaseFile, MissingFileAndDirectory) {
  const LoadedCase missing = sipdem::load_case("/nonexistent/dir/case.toml");
  ASSERT_EQ(missing.errors.size(), 1u);
  EXPECT_EQ(missing.errors[0].where, "/nonexistent/dir/case.toml");
  EXPECT_EQ(missing.errors[0].key, "(file)");
  EXPECT_NE(missing.errors[0].message.find("no such file"), std::string::npos) << missing.errors[0].text();
  const LoadedCase dir = sipdem::load_case(SIPDEM_EXAMPLES_DIR);
  ASSERT_EQ(dir.errors.size(), 1u);
  EXPECT_NE(dir.errors[0].message.find("is a directory"), std::string::npos) << dir.errors[0].text();
}

// --set overrides.

TEST(CaseFile, SetOverrideChangesValues) {
  const std::string text = read_text(example_path);
  const LoadedCase c = parse_case(text, "case.toml",
                                  {"hopper.base_angle=65", "particles.count=500", "contact.friction=0.3",
                                   "output.dir=out/elsewhere", "particles.shape=\"circle\"", "simulation.dt=auto"});
  ASSERT_TRUE(c.ok()) << all_errors(c);
  EXPECT_DOUBLE_EQ(c.def.hopper.base_angle, 65.0);
  EXPECT_EQ(c.def.particles.count, 500);
  EXPECT_DOUBLE_EQ(c.def.contact.friction, 0.3);
  EXPECT_EQ(c.def.output.dir, "out/elsewhere");
  EXPECT_EQ(c.def.particles.shape, sipdem::ShapeKind::circle);
  EXPECT_FALSE(c.def.simulation.dt.has_value());
  EXPECT_DOUBLE_EQ(c.resolved.def.hopper.base_angle, 65.0);
}

// The neighbour skin: "auto" is half a sub-sphere diameter, three roundings for spheropolygons
// (docs/benchmarks.md); a set one is the stepper's, and `check` prints either with its reason.
TEST(CaseFile, SkinIsAutoOrAsSetAndReachesTheStepper) {
  const std::string text = read_text(example_path);
  const LoadedCase subspheres = parse_case(text, "case.toml");
  ASSERT_TRUE(subspheres.ok()) << all_errors(subspheres);
  EXPECT_DOUBLE_EQ(subspheres.resolved.skin, 0.5 * subspheres.def.subspheres.diameter);
  const LoadedCase rounded = parse_case(text, "case.toml", {"particles.representation=spheropolygon"});
  ASSERT_TRUE(rounded.ok()) << all_errors(rounded);
  EXPECT_DOUBLE_EQ(rounded.resolved.skin, 3.0 * rounded.resolved.spheropolygon.rounding);
  EXPECT_NE(sipdem::describe_resolved(rounded.resolved).find("# auto: 3 spheropolygon roundings"), std::string::npos);
  const LoadedCase set = parse_case(text, "case.toml", {"simulation.skin=2.5e-4"});
  ASSERT_TRUE(set.ok()) << all_errors(set);
  EXPECT_EQ(sipdem::case_stepper(set.resolved).neighbor.skin, 2.5e-4);
  EXPECT_NE(sipdem::describe_resolved(set.resolved).find("skin = 0.00025            # set in the case file"),
            std::string::npos);
  EXPECT_NE(sipdem::case_fingerprint(set.resolved), sipdem::case_fingerprint(subspheres.resolved));
}

TEST(CaseFile, SetOverrideAddsAMissingSection) {
  const LoadedCase c = parse_case("[particles]\nsides = 5\n", "case.toml", {"hopper.orifice=0.03"});
  ASSERT_TRUE(c.ok()) << all_errors(c);
  EXPECT_DOUBLE_EQ(c.def.hopper.orifice, 0.03);
  EXPECT_EQ(c.def.particles.sides, 5);
}

TEST(CaseFile, LaterSetWins) {
  const LoadedCase c = parse_case("[particles]\nsides = 5\n", "case.toml", {"particles.sides=7", "particles.sides=8"});
  ASSERT_TRUE(c.ok()) << all_errors(c);
  EXPECT_EQ(c.def.particles.sides, 8);
}

struct BadSet {
  const char* name;
  const char* arg;
  const char* key;
  const char* expected;
};

void PrintTo(const BadSet& row, std::ostream* os) { *os << "--set " << row.arg; }

class CaseFileBadSet : public testing::TestWithParam<BadSet> {};

TEST_P(CaseFileBadSet, MessageNamesTheSetArgument) {
  const BadSet& row = GetParam();
  const LoadedCase c = parse_case(read_text(example_path), "case.toml", {row.arg});
  ASSERT_FALSE(c.ok()) << "accepted --set " << row.arg;
  const CaseError& e = c.errors.front();
  SCOPED_TRACE(e.text());
  EXPECT_EQ(e.where, std::string("--set ") + row.arg);
  EXPECT_EQ(e.key, row.key);
  EXPECT_NE(e.message.find(row.expected), std::string::npos) << "the message lacks: " << row.expected;
  EXPECT_NE(e.message.find("expected"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(
    CaseFile, CaseFileBadSet,
    testing::Values(BadSet{"no_equals", "contact.friction", "contact.friction", "expected section.key=value"},
                    BadSet{"no_dot", "friction=0.3", "friction=0.3", "expected section.key=value"},
                    BadSet{"empty_section", ".friction=0.3", ".friction=0.3", "expected section.key=value"},
                    BadSet{"empty_key", "contact.=0.3", "contact.=0.3", "expected section.key=value"},
                    BadSet{"unknown_key", "contact.frction=0.3", "contact.frction", "did you mean friction?"},
                    BadSet{"unknown_section", "contakt.friction=0.3", "contakt", "did you mean contact?"},
                    BadSet{"out_of_range", "contact.friction=-1", "contact.friction", ">= 0"},
                    BadSet{"not_a_number", "contact.friction=abc", "contact.friction", "a friction coefficient"},
                    BadSet{"float_for_integer", "particles.sides=2.5", "particles.sides", "a whole number"},
                    BadSet{"empty_value", "hopper.width=", "hopper.width", "a bin width"},
                    BadSet{"inconsistent", "hopper.width=0.01", "hopper.orifice", "expected orifice < width"}),
    [](const testing::TestParamInfo<BadSet>& row) { return std::string(row.param.name); });

// --- process level: the sipdem program ------------------------------------------------

struct Outcome {
  int status = -1;  // exit status, or -1 when it did not exit normally
  std::string out, err;
};

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "sipdem_cli_XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name, std::ios::binary) << text;
    return path_ / name;
  }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(path_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  fs::path path_;
};

// Runs sipdem with `args` (already quoted) from directory `cwd`, capturing both streams.
// `timeout` guards against a case that is wrongly accepted and starts simulating.
Outcome run_sipdem(const TempDir& tmp, const std::string& args, const fs::path& cwd) {
  const fs::path out = tmp.path() / ".stdout", err = tmp.path() / ".stderr";
  const std::string cmd = "cd " + quoted(cwd.string()) + " && timeout 60 " + quoted(SIPDEM_BINARY) + " " + args + " >" +
                          quoted(out.string()) + " 2>" + quoted(err.string());
  const int raw = std::system(cmd.c_str());
  Outcome o;
  if (raw != -1 && WIFEXITED(raw)) o.status = WEXITSTATUS(raw);
  o.out = read_text(out);
  o.err = read_text(err);
  fs::remove(out);
  fs::remove(err);
  return o;
}

// A subset of the rows, one per class, through the program: run (with --out at a
// directory that does not exist yet) and check both refuse with 2.
const std::vector<BadCase> cli_rows() {
  const std::vector<std::string> names = {
      "unknown_key",      "unknown_section",    "float_for_integer",     "string_for_number",
      "sides_below_3",    "restitution_zero",   "base_angle_90",         "orifice_wider_than_bin",
      "count_cannot_fit", "dt_above_stability", "subsphere_not_smaller", "syntax_missing_equals", "bad_placement", "bad_circle_cover",
      "empty_file",       "binary_elf",         "refill_not_a_flag",     "obstacle_bad_shape",    "obstacle_diameter_zero",
      "obstacle_length_string", "obstacle_height_negative", "obstacle_disc_without_diameter",
      "obstacle_disc_with_length", "obstacle_wider_than_bin", "obstacle_disc_below_orifice",
      "unclog_unknown", "detect_time_zero", "detect_time_and_clog_time", "avalanches_negative",
      "avalanches_without_unclog", "blow_acceleration_zero", "blow_duration_string", "blow_key_when_vibrating",
      "vibrate_amplitude_negative", "vibrate_frequency_zero", "vibrate_duration_zero", "vibrate_key_when_blowing",
      "outlet_bins_too_few", "outlet_bins_float", "outlet_band_zero", "outlet_band_too_high", "outlet_band_string",
      "outlet_unknown_key",
      "species_unknown_key", "species_not_tables", "species_shape_key_in_particles", "species_name_not_a_word",
      "species_name_twice", "species_bad_shape", "species_sides_below_3", "species_aspect_ratio_below_1",
      "species_vertex_not_a_pair", "species_vertices_file_missing", "species_area_negative", "species_density_zero",
      "species_friction_negative", "species_fraction_zero", "species_count_zero", "species_fraction_and_count",
      "species_without_share", "species_mixed_shares", "species_fractions_not_one", "species_counts_not_the_total",
      "species_bad_distribution", "species_spread_without_distribution", "species_distribution_without_spread",
      "species_spread_too_large", "species_small_grain_below_subsphere"};
  std::vector<BadCase> rows;
  for (const auto& n : names)
    for (const auto& r : bad_cases())
      if (n == r.name) rows.push_back(r);
  return rows;
}

class CliBadInput : public testing::TestWithParam<BadCase> {};

TEST_P(CliBadInput, RunExitsTwoAndWritesNothing) {
  const BadCase& row = GetParam();
  TempDir tmp;
  const fs::path case_path = tmp.write("case.toml", row.text);
  const fs::path out_dir = tmp.path() / "results" / "run1";
  const Outcome o =
      run_sipdem(tmp, "run " + quoted(case_path.string()) + " --out " + quoted(out_dir.string()), tmp.path());
  SCOPED_TRACE(o.err);
  EXPECT_EQ(o.status, 2);
  const std::string where = case_path.string() + (row.line > 0 ? ":" + std::to_string(row.line) : "");
  EXPECT_NE(o.err.find(where + ": " + row.key + ": "), std::string::npos)
      << "stderr lacks " << where << ": " << row.key;
  EXPECT_NE(o.err.find(row.expected), std::string::npos);
  EXPECT_FALSE(fs::exists(out_dir));
  EXPECT_FALSE(fs::exists(tmp.path() / "results"));
  EXPECT_EQ(tmp.listing(), std::vector<std::string>{"case.toml"}) << "something was written";
  EXPECT_EQ(o.out, "") << "nothing on stdout for bad input";
}

TEST_P(CliBadInput, CheckExitsTwo) {
  const BadCase& row = GetParam();
  TempDir tmp;
  const fs::path case_path = tmp.write("case.toml", row.text);
  const Outcome o = run_sipdem(tmp, "check " + quoted(case_path.string()), tmp.path());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find(row.key), std::string::npos) << o.err;
}

INSTANTIATE_TEST_SUITE_P(Cli, CliBadInput, testing::ValuesIn(cli_rows()), row_name);

TEST(CaseFile, OversizedFileIsNotRead) {
  TempDir tmp;
  const fs::path big = tmp.write("big.toml", std::string(2 << 20, '#'));
  const LoadedCase c = sipdem::load_case(big.string());
  ASSERT_EQ(c.errors.size(), 1u);
  EXPECT_EQ(c.errors[0].key, "(file)");
  EXPECT_NE(c.errors[0].message.find("expected a case file of at most"), std::string::npos) << c.errors[0].text();
}

TEST(Cli, CheckAcceptsTheExample) {
  TempDir tmp;
  const Outcome o = run_sipdem(tmp, "check " + quoted(example_path), tmp.path());
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("is valid"), std::string::npos);
}

TEST(Cli, RunWithoutOutWritesNothingOnBadInput) {
  // No --out: output.dir of the case (relative to the working directory) must not appear.
  TempDir tmp;
  const fs::path case_path = tmp.write("case.toml", "[output]\ndir = \"out/here\"\n[particles]\nsides = 1\n");
  const Outcome o = run_sipdem(tmp, "run case.toml", tmp.path());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("case.toml:4: particles.sides: "), std::string::npos) << o.err;
  EXPECT_EQ(tmp.listing(), std::vector<std::string>{"case.toml"});
}

TEST(Cli, MissingCaseFile) {
  TempDir tmp;
  const fs::path out_dir = tmp.path() / "out";
  const std::string missing = (tmp.path() / "no_such_case.toml").string();
  const Outcome o = run_sipdem(tmp, "run " + quoted(missing) + " --out " + quoted(out_dir.string()), tmp.path());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find(missing + ": (file): no such file"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out_dir));
  EXPECT_EQ(run_sipdem(tmp, "check " + quoted(missing), tmp.path()).status, 2);
}

TEST(Cli, DirectoryAsCaseFile) {
  TempDir tmp;
  const Outcome o = run_sipdem(tmp, "check " + quoted(tmp.path().string()), tmp.path());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("is a directory"), std::string::npos) << o.err;
}

TEST(Cli, BadSetNamesTheArgument) {
  TempDir tmp;
  const fs::path out_dir = tmp.path() / "out";
  struct Row {
    const char* arg;
    const char* shown;
  };
  for (const Row& r : {Row{"contact.friction", "--set contact.friction: contact.friction: "},
                       Row{"contact.frction=0.3", "--set contact.frction=0.3: contact.frction: "},
                       Row{"contact.friction=-1", "--set contact.friction=-1: contact.friction: "}}) {
    SCOPED_TRACE(r.arg);
    const Outcome o = run_sipdem(
        tmp, "run " + quoted(example_path) + " --out " + quoted(out_dir.string()) + " --set " + quoted(r.arg),
        tmp.path());
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_NE(o.err.find(r.shown), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(out_dir));
  }
  const Outcome c = run_sipdem(tmp, "check " + quoted(example_path) + " --set contact.friction=abc", tmp.path());
  EXPECT_EQ(c.status, 2);
  EXPECT_NE(c.err.find("--set contact.friction=abc: contact.friction: found \"abc\""), std::string::npos) << c.err;
}

TEST(Cli, CommandLineErrorsExitTwo) {
  TempDir tmp;
  const fs::path out_dir = tmp.path() / "out";
  const std::string ex = quoted(example_path), out = quoted(out_dir.string());
  const std::vector<std::string> cases = {"run",
                                          "",
                                          "frobnicate",
                                          "run " + ex + " --out " + out + " --threads -2",
                                          "run " + ex + " --out " + out + " --threads many",
                                          "run " + ex + " --out " + out + " --bogus",
                                          "shape --sides 2"};
  for (const std::string& args : cases) {
    SCOPED_TRACE(args);
    const Outcome o = run_sipdem(tmp, args, tmp.path());
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_FALSE(fs::exists(out_dir));
  }
}

// --- outlines: every invalid class refused by the program, at its file, line and vertex ---

struct BadOutline {
  const char* name;
  std::string particles;  // the [particles] lines of the case
  std::string csv;        // grain.csv beside it ("" = none)
  const char* file;       // the file the error names: "case.toml" or "grain.csv"
  int line;
  const char* key;
  const char* expected;
};

const std::vector<BadOutline>& bad_outlines() {
  static const std::vector<BadOutline> rows = {
      {"repeated_vertex", "vertices = [\n  [0, 0],\n  [1, 0],\n  [1, 1],\n  [1, 0],\n  [0, 1],\n]\n", "", "case.toml",
       8, "particles.vertices", "vertex 4 (1, 0): repeats vertex 2"},
      {"zero_area", "vertices = [\n  [0, 0],\n  [1, 1],\n  [2, 2],\n]\n", "", "case.toml", 5, "particles.vertices",
       "vertex 1 (0, 0): the outline encloses no area"},
      {"two_vertices", "vertices = [\n  [0, 0],\n  [1, 1],\n]\n", "", "case.toml", 6, "particles.vertices",
       "at least 3 vertices"},
      {"self_intersecting", "vertices_file = \"grain.csv\"\n", "# a bow tie\n0,0\n2,2\n2,0\n0,1\n", "grain.csv", 4,
       "particles.vertices_file", "vertex 3 (2, 0): its side to the next vertex crosses"},
      {"repeated_in_file", "vertices_file = \"grain.csv\"\n", "0,0\n1,0\n1,1\n0,1\n0,0\n", "grain.csv", 5,
       "particles.vertices_file", "vertex 5 (0, 0): repeats vertex 1"},
      {"not_a_vertex_line", "vertices_file = \"grain.csv\"\n", "0,0\n1,0\n1;1\n", "grain.csv", 3,
       "particles.vertices_file", "expected one vertex as two numbers x,y"},
      // A 100:1 sliver of 6.5 mm^2 is 0.25 mm wide, below d_s = 0.36 mm.
      {"too_thin_for_ds", "vertices_file = \"grain.csv\"\n", "0,0\n100,0\n100,1\n0,1\n", "grain.csv", 2,
       "particles.vertices_file", "vertex 2 (100, 0): its side to the next vertex vanishes when moved inward for "
                                  "sub-spheres of d_s"},
  };
  return rows;
}

class CliBadOutline : public testing::TestWithParam<BadOutline> {};

TEST_P(CliBadOutline, RunExitsTwoNamingFileLineAndVertexAndWritesNothing) {
  const BadOutline& row = GetParam();
  TempDir tmp;
  const fs::path case_path =
      tmp.write("case.toml", "[particles]\nshape = \"vertices\"\ncount = 50\n" + row.particles);
  std::vector<std::string> files = {"case.toml"};
  if (!row.csv.empty()) {
    tmp.write("grain.csv", row.csv);
    files.push_back("grain.csv");
  }
  const fs::path out_dir = tmp.path() / "results";
  const Outcome o =
      run_sipdem(tmp, "run " + quoted(case_path.string()) + " --out " + quoted(out_dir.string()), tmp.path());
  SCOPED_TRACE(o.err);
  EXPECT_EQ(o.status, 2);
  const std::string where = (tmp.path() / row.file).string() + ":" + std::to_string(row.line);
  EXPECT_NE(o.err.find(where + ": " + row.key + ": "), std::string::npos) << "stderr lacks " << where << ": " << row.key;
  EXPECT_NE(o.err.find(row.expected), std::string::npos);
  EXPECT_FALSE(fs::exists(out_dir));
  EXPECT_EQ(tmp.listing(), files) << "something was written";
  EXPECT_EQ(o.out, "");
}

INSTANTIATE_TEST_SUITE_P(Cli, CliBadOutline, testing::ValuesIn(bad_outlines()),
                         [](const testing::TestParamInfo<BadOutline>& row) { return std::string(row.param.name); });

// A concave outline is taken under representation = "spheropolygon" (its core cut into convex
// pieces); one whose arms are thinner than twice the rounding has no core and is refused at
// the vertices.
TEST(CaseFileOutline, TakesAConcaveSpheropolygonRefusesTooThinOnesAndAThinRectangle) {
  const LoadedCase concave = parse_case(
      "[particles]\nshape = \"vertices\"\nvertices = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 3], [0, 3]]\n"
      "representation = \"spheropolygon\"\ncount = 100\n",
      "l.toml");
  ASSERT_TRUE(concave.ok()) << concave.errors[0].text();
  EXPECT_EQ(concave.resolved.spheropolygon.piece_count(), 2u);
  // bars 40:1 crossing: 79 w^2 = 6.5 mm^2, w = 0.29 mm, below 2 r = d_s = 0.36 mm
  const LoadedCase thin_cross = parse_case(
      "[particles]\nshape = \"vertices\"\nvertices = [[1, -40], [1, -1], [40, -1], [40, 1], [1, 1], [1, 40], "
      "[-1, 40], [-1, 1], [-40, 1], [-40, -1], [-1, -1], [-1, -40]]\nrepresentation = \"spheropolygon\"\n",
      "x.toml");
  ASSERT_EQ(thin_cross.errors.size(), 1u);
  EXPECT_EQ(thin_cross.errors[0].where, "x.toml:3");
  EXPECT_EQ(thin_cross.errors[0].key, "particles.vertices");
  EXPECT_NE(thin_cross.errors[0].message.find("spheropolygon rounding"), std::string::npos) << thin_cross.errors[0].text();
  // 6.5 mm^2 at 60:1 is 0.33 mm wide, below d_s = 0.36 mm.
  const LoadedCase thin = parse_case("[particles]\nshape = \"rectangle\"\naspect_ratio = 60.0\n", "r.toml");
  ASSERT_EQ(thin.errors.size(), 1u);
  EXPECT_EQ(thin.errors[0].where, "r.toml:3");
  EXPECT_EQ(thin.errors[0].key, "particles.aspect_ratio");
  const LoadedCase ok = parse_case("[particles]\nshape = \"rectangle\"\naspect_ratio = 40.0\ncount = 100\n", "r.toml");
  EXPECT_TRUE(ok.ok()) << (ok.errors.empty() ? "" : ok.errors[0].text());
  const LoadedCase convex = parse_case(
      "[particles]\nshape = \"rectangle\"\naspect_ratio = 3.0\nrepresentation = \"spheropolygon\"\ncount = 100\n",
      "r.toml");
  ASSERT_TRUE(convex.ok()) << convex.errors[0].text();
  EXPECT_EQ(convex.resolved.spheropolygon.core.size(), 4u);
}

TEST(Cli, ShapePrintsAnOutlinesDescriptorsAndDrawsItsCover) {
  TempDir tmp;
  const fs::path png = tmp.path() / "cross.png";
  const std::string cross = std::string(SIPDEM_EXAMPLES_DIR) + "/hopper_cross.toml";
  const Outcome o = run_sipdem(tmp, "shape --case " + quoted(cross) + " --png " + quoted(png.string()), tmp.path());
  ASSERT_EQ(o.status, 0) << o.err;
  // The plus of 3:1 bars: A = 5 of a 3 x 3 square less four corner triangles (hull 7).
  EXPECT_NE(o.out.find("convexity             0.714286"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("aspect ratio          1.000000"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("48 of diameter 0.00036 m, on_border"), std::string::npos) << o.out;
  ASSERT_TRUE(fs::exists(png));
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.string().c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(s), 800);
  cairo_surface_destroy(s);
  const Outcome rod = run_sipdem(tmp, "shape --shape rectangle --aspect-ratio 3", tmp.path());
  ASSERT_EQ(rod.status, 0) << rod.err;
  EXPECT_NE(rod.out.find("aspect ratio          3.000000"), std::string::npos) << rod.out;
  // A case gives the whole shape and cover: a shape option beside it is refused.
  EXPECT_EQ(run_sipdem(tmp, "shape --case " + quoted(cross) + " --placement inset", tmp.path()).status, 2);
  // A bad outline: exit 2, the file and line named, no picture.
  tmp.write("bow.csv", "0,0\n1,1\n1,0\n0,1.5\n");
  const fs::path bad_png = tmp.path() / "bow.png";
  const Outcome bad = run_sipdem(tmp, "shape --vertices-file bow.csv --png " + quoted(bad_png.string()), tmp.path());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("bow.csv:3: particles.vertices_file: vertex 3 (1, 0)"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(bad_png));
}

}  // namespace
