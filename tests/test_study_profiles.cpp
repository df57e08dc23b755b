// The profiles study and the flat-bottomed silo of the Beverloo study: their presets'
// cases and overrides, validation of their options, study.toml round trip, and the
// collapse of outlet profiles read back from a case's outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "sipdem/study/profiles_study.hpp"
#include "sipdem/study/study_plan.hpp"

#include "messages.hpp"

namespace {

using namespace sipdem::study;
using sipdem::any_mentions;

bool has(const std::vector<std::string>& sets, const std::string& set) {
  return std::find(sets.begin(), sets.end(), set) != sets.end();
}

bool has_key(const std::vector<std::string>& sets, const std::string& key) {
  return std::any_of(sets.begin(), sets.end(), [&](const std::string& s) { return s.starts_with(key + "="); });
}

TEST(ProfilesStudyPlan, QuickPresetIsDiscsAtTwoWidthsOfTheRefilledFlatSilo) {
  const StudySettings s = *preset_settings(StudyKind::profiles, "quick");
  EXPECT_TRUE(validate(s).empty());
  const double d = silo_equivalent_diameter();
  const auto cases = study_cases(s);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_NEAR(cases[0].orifice / d, 5.0, 1e-12);
  EXPECT_NEAR(cases[1].orifice / d, 7.0, 1e-12);
  EXPECT_EQ(cases[0].name, "circle_a0_D14.3841_s1");
  const double width = profiles_silo_width(cases[1].orifice);
  for (const StudyCase& c : cases) {
    EXPECT_EQ(c.shape, "circle");
    EXPECT_TRUE(has(c.sets, "hopper.base_angle=0.0")) << c.name;
    EXPECT_TRUE(has(c.sets, "hopper.refill=true")) << c.name;
    EXPECT_TRUE(has(c.sets, "simulation.end_time=1.5")) << c.name;
    EXPECT_TRUE(has(c.sets, fmt::format("hopper.width={}", width))) << c.name;
    EXPECT_TRUE(has(c.sets, fmt::format("particles.count={}", s.count))) << c.name;
    EXPECT_FALSE(has_key(c.sets, "clogging.unclog")) << c.name;
  }
  for (const char* preset : {"default", "paper"}) {
    const StudySettings p = *preset_settings(StudyKind::profiles, preset);
    EXPECT_TRUE(validate(p).empty()) << preset;
    EXPECT_EQ(p.orifices.size(), 6u) << preset;
    EXPECT_GT(p.end_time, s.end_time) << preset;
  }
}

// The bin's refill supply (W / d) sqrt(g / (2 d)) particles/s is twice the Beverloo
// outflow 0.85 sqrt(g) (D - 1.5 d)^(3/2) / A of the widest orifice, and the bin at least 4 D.
TEST(ProfilesStudyPlan, SiloWidthSuppliesTwiceTheWidestOutflow) {
  const double d = silo_equivalent_diameter(), g = 9.81, area = 6.5e-6;
  for (double x : {7.0, 10.0, 14.0}) {
    const double D = x * d, W = profiles_silo_width(D);
    const double supply = W / d * std::sqrt(g / (2.0 * d));
    const double outflow = 0.85 * std::sqrt(g) * std::pow(D - 1.5 * d, 1.5) / area;
    EXPECT_NEAR(supply / outflow, 2.0, 1e-9) << x;
    EXPECT_GE(W, 4.0 * D) << x;
  }
  EXPECT_DOUBLE_EQ(profiles_silo_width(2.0 * d), 8.0 * d);  // a narrow orifice: 4 D wins
}

TEST(ProfilesStudyPlan, ValidationNamesTheOption) {
  StudySettings s = *preset_settings(StudyKind::profiles, "quick");
  s.base_angles = {70.0};
  s.end_time = 0.0;
  s.avalanches = 3;
  s.sets = {"simulation.end_time=4.0"};
  const auto e = validate(s);
  EXPECT_TRUE(any_mentions(e, "--angles: the profiles study runs the flat-bottomed silo"));
  EXPECT_TRUE(any_mentions(e, "--end-time: 0; expected the simulated seconds of each case, > 0"));
  EXPECT_TRUE(any_mentions(e, "--avalanches: only `sipdem study clogging`"));
  EXPECT_TRUE(any_mentions(e, "the study sets simulation.end_time for every case; use --end-time"));
  StudySettings b = *preset_settings(StudyKind::beverloo, "quick");
  b.end_time = 2.0;
  EXPECT_TRUE(any_mentions(validate(b), "--end-time: only `sipdem study profiles`"));
  b.end_time = 0.0;
  b.sets = {"simulation.end_time=4.0"};
  EXPECT_TRUE(validate(b).empty());  // other studies take the end time as any key
}

TEST(ProfilesStudyPlan, StudyFileRoundTrips) {
  StudySettings s = *preset_settings(StudyKind::profiles, "quick");
  s.end_time = 2.5;
  const StudyFileRead r = parse_study_file(study_file_text(s), "study.toml");
  EXPECT_TRUE(r.errors.empty());
  EXPECT_EQ(r.settings, s);
  EXPECT_EQ(r.settings.kind, StudyKind::profiles);
}

TEST(BeverlooFlatSilo, AngleZeroCasesGetTheFlatSiloAndTheOthersTheHopper) {
  StudySettings s = *preset_settings(StudyKind::beverloo, "quick");
  s.base_angles = {0.0, 70.0};
  ASSERT_TRUE(validate(s).empty());
  const auto cases = study_cases(s);
  ASSERT_EQ(cases.size(), 2u * 5u * 2u);  // two angles x five widths x two seeds
  int flat = 0;
  for (const StudyCase& c : cases) {
    if (c.base_angle == 0.0) {
      ++flat;
      EXPECT_TRUE(has(c.sets, "hopper.base_angle=0.0")) << c.name;
      EXPECT_TRUE(has(c.sets, "hopper.width=0.1")) << c.name;  // 2.5 x 40 mm = 0.1 m
      EXPECT_TRUE(has(c.sets, "hopper.clog_time=0.5")) << c.name;
      EXPECT_FALSE(has_key(c.sets, "hopper.refill")) << c.name;
      // 300 grains are raised to a bed 2 x 40 mm high: 0.82 x 0.1 m x 0.08 m / 6.5 mm^2.
      EXPECT_TRUE(has(c.sets, "particles.count=1010")) << c.name;
    } else {
      EXPECT_TRUE(has(c.sets, "particles.count=300")) << c.name;
      EXPECT_FALSE(has_key(c.sets, "hopper.width")) << c.name;
      EXPECT_FALSE(has_key(c.sets, "hopper.clog_time")) << c.name;
    }
  }
  EXPECT_EQ(flat, 10);
  EXPECT_EQ(cases[0].name, "circle_a0_D20_s1");
  // A wider orifice widens the flat silo to 2.5 D.
  EXPECT_TRUE(has(beverloo_flat_silo_sets({0.02, 0.06}), "hopper.width=0.15"));
  // A count above the bed's minimum is kept.
  EXPECT_EQ(beverloo_flat_silo_count({0.02, 0.04}, 2000), 2000);
}

TEST(BeverlooFlatSilo, OnlyTheBeverlooStudyTakesAngleZero) {
  StudySettings b = *preset_settings(StudyKind::beverloo, "quick");
  b.base_angles = {-5.0, 90.0};
  const auto e = validate(b);
  EXPECT_TRUE(any_mentions(e, "--angles: -5 is not a base angle; expected degrees in [0, 90) (0: the flat-bottomed silo)"));
  EXPECT_TRUE(any_mentions(e, "--angles: 90 is not a base angle"));
  StudySettings r = *preset_settings(StudyKind::roundness, "quick");
  r.base_angles = {0.0};
  EXPECT_TRUE(any_mentions(validate(r), "--angles: 0 is not a base angle; expected degrees in (0, 90)"));
}

TEST(ProfilesStudyResults, ProfileIsCollapsedByItsFit) {
  const nlohmann::json summary{{"shape", {{"equivalent_diameter", 0.002}}},
                               {"outlet", {{"v0", 0.5}, {"v0_over_sqrt_gD", 1.13}, {"r2", 0.97}}}};
  const std::string csv =
      "x_over_D,v_y,solid_fraction,samples,fit_v_y\n"
      "-0.25,-0.4,0.5,10,-0.43\n"
      "0,-0.5,0.6,10,-0.5\n"
      "0.375,,0,0,-0.33\n";  // a bin without solid: no velocity
  const ProfileCase c = profile_case("circle", 0.02, 2, summary, csv);
  EXPECT_DOUBLE_EQ(*c.v0, 0.5);
  EXPECT_DOUBLE_EQ(*c.r2, 0.97);
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_DOUBLE_EQ(c.points[0].two_x_over_D, -0.5);
  EXPECT_DOUBLE_EQ(c.points[0].v_over_v0, 0.8);
  EXPECT_DOUBLE_EQ(c.points[1].v_over_v0, 1.0);
  const std::string table = profiles_csv({c});
  EXPECT_NE(table.find("circle,0.02,0.002,10,2,0.5,1.13,0.97,-0.5,0.8,0.866025\n"), std::string::npos) << table;
  // Without a fit the case keeps one row with empty cells, and no points.
  const nlohmann::json unfitted{{"shape", {{"equivalent_diameter", 0.002}}},
                                {"outlet", {{"v0", nullptr}, {"v0_over_sqrt_gD", nullptr}, {"r2", nullptr}}}};
  const ProfileCase u = profile_case("circle", 0.02, 1, unfitted, csv);
  EXPECT_TRUE(u.points.empty());
  EXPECT_NE(profiles_csv({u}).find("circle,0.02,0.002,10,1,,,,,,\n"), std::string::npos);
  EXPECT_DOUBLE_EQ(self_similar_curve(0.6), 0.8);
  EXPECT_DOUBLE_EQ(self_similar_curve(1.2), 0.0);
  const auto plot = collapsed_profiles_plot({c});
  ASSERT_EQ(plot.series.size(), 2u);  // the case and the self-similar curve
  EXPECT_EQ(plot.series.back().id, "series-self-similar");
  EXPECT_DOUBLE_EQ(plot.series.back().y[50], 1.0);  // u = 0
}

}  // namespace
