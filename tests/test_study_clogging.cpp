// The clogging study: its quick preset's cases and overrides, validation of its options,
// study.toml round trip, the pooling of avalanche sizes over seeds, and the two fits of
// <s>(D/d) against sizes generated from known parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "sipdem/study/clogging_fits.hpp"
#include "sipdem/study/clogging_study.hpp"
#include "sipdem/study/study_plan.hpp"

#include "messages.hpp"

namespace {

using namespace sipdem::study;
using sipdem::any_mentions;

bool has(const std::vector<std::string>& sets, const std::string& set) {
  return std::find(sets.begin(), sets.end(), set) != sets.end();
}

TEST(CloggingStudyPlan, QuickPresetIsTwoShapesAtTwoWidthsOfTheRefilledFlatSilo) {
  const StudySettings s = *preset_settings(StudyKind::clogging, "quick");
  EXPECT_TRUE(validate(s).empty());
  const double d = silo_equivalent_diameter();
  EXPECT_NEAR(d, 2.8768e-3, 1e-7);  // sqrt(4 A / pi), A = 6.5e-6 m^2
  const auto cases = study_cases(s);
  ASSERT_EQ(cases.size(), 4u);  // circle, hexagon x 3, 3.5 d_eq x one seed
  EXPECT_EQ(cases[0].shape, "circle");
  EXPECT_EQ(cases[2].shape, "hexagon");
  EXPECT_NEAR(cases[0].orifice / d, 3.0, 1e-12);
  EXPECT_NEAR(cases[1].orifice / d, 3.5, 1e-12);
  EXPECT_EQ(cases[0].name, "circle_a0_D8.63044_s1");  // D in mm
  for (const StudyCase& c : cases) {
    EXPECT_TRUE(has(c.sets, "hopper.base_angle=0.0")) << c.name;
    EXPECT_TRUE(has(c.sets, "hopper.refill=true")) << c.name;
    EXPECT_TRUE(has(c.sets, "clogging.unclog=\"blow\"")) << c.name;
    EXPECT_TRUE(has(c.sets, fmt::format("clogging.avalanches={}", s.avalanches))) << c.name;
    EXPECT_TRUE(has(c.sets, fmt::format("particles.count={}", s.count))) << c.name;
    EXPECT_TRUE(has(c.sets, "hopper.width=0.05")) << c.name;
  }
  EXPECT_TRUE(has(cases[2].sets, "particles.sides=6"));
  EXPECT_GT(preset_settings(StudyKind::clogging, "default")->avalanches, s.avalanches);
}

TEST(CloggingStudyPlan, ValidationNamesTheOption) {
  StudySettings s = *preset_settings(StudyKind::clogging, "quick");
  s.base_angles = {70.0};
  s.avalanches = 0;
  s.sets = {"clogging.avalanches=3"};
  const auto e = validate(s);
  EXPECT_TRUE(any_mentions(e, "--angles: the clogging study runs the flat-bottomed silo"));
  EXPECT_TRUE(any_mentions(e, "--avalanches: 0"));
  EXPECT_TRUE(any_mentions(e, "the study sets clogging.avalanches for every case; use --avalanches"));
  StudySettings r = *preset_settings(StudyKind::roundness, "quick");
  r.avalanches = 5;
  EXPECT_TRUE(any_mentions(validate(r), "--avalanches: only `sipdem study clogging`"));
}

TEST(CloggingStudyPlan, StudyFileRoundTrips) {
  StudySettings s = *preset_settings(StudyKind::clogging, "quick");
  s.avalanches = 7;
  const StudyFileRead r = parse_study_file(study_file_text(s), "study.toml");
  EXPECT_TRUE(r.errors.empty());
  EXPECT_EQ(r.settings, s);
}

TEST(CloggingStudyResults, SizesArePooledOverSeeds) {
  const nlohmann::json summary{{"shape", {{"equivalent_diameter", 0.002}}}};
  const std::string header = "index,start,end,size,duration,clog_duration,arch_size,arch_span,arch_height\n";
  const CloggingCase a = clogging_case("circle", 0, 0.006, 1, summary, header + "0,0.1,0.5,10,0.4,0.2,3,0.006,0.001\n"
                                                                                "1,0.8,1.0,20,0.2,0.2,,,\n");
  const CloggingCase b = clogging_case("circle", 0, 0.006, 2, summary, header + "0,0.1,0.5,30,0.4,0.2,,,\n");
  EXPECT_EQ(a.sizes, (std::vector<double>{10.0, 20.0}));
  const auto rows = aggregate_clogging({a, b});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].repeats, 2);
  EXPECT_EQ(rows[0].size.avalanches, 3);
  EXPECT_DOUBLE_EQ(rows[0].size.mean, 20.0);
  EXPECT_NEAR(*rows[0].size.standard_error, 10.0 / std::sqrt(3.0), 1e-12);  // sd 10 over 3 avalanches
  const std::string csv = clogging_csv({a, b}, rows);
  EXPECT_NE(csv.find("case,circle,0,0.006,0.002,3,1,1,2,15,5\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("mean,circle,0,0.006,0.002,3,,2,3,20,5.7735\n"), std::string::npos) << csv;
}

std::vector<CloggingRow> rows_of(const std::vector<SizePoint>& pts) {
  std::vector<CloggingRow> rows;
  for (const SizePoint& p : pts) rows.push_back({"circle", 0, p.x * 0.002, 0.002, 1, {30, p.mean, 1.0}});
  return rows;
}

TEST(CloggingFits, ExponentialSquareRecoversItsParameters) {
  std::vector<SizePoint> pts;
  for (double x : {3.0, 3.5, 4.0, 4.5}) pts.push_back({x, exponential_square_size({2.0, 0.3, 0.0}, x)});
  const auto f = fit_exponential_square(pts);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->A, 2.0, 1e-9);
  EXPECT_NEAR(f->B, 0.3, 1e-12);
  EXPECT_LT(f->rms_log_residual, 1e-12);
  EXPECT_FALSE(fit_exponential_square({{3.0, 5.0}, {3.0, 6.0}}));
}

TEST(CloggingFits, PowerDivergenceRecoversItsParameters) {
  const PowerDivergenceFit truth{50.0, 5.2, 2.5, 0.0};
  std::vector<SizePoint> pts;
  for (double x : {3.0, 3.5, 4.0, 4.5}) pts.push_back({x, power_divergence_size(truth, x)});
  const auto f = fit_power_divergence(pts);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->x_c, 5.2, 1e-7);
  EXPECT_NEAR(f->gamma, 2.5, 1e-6);
  EXPECT_NEAR(f->C, 50.0, 1e-4);
  EXPECT_LT(f->rms_log_residual, 1e-6);
  // Each form fits its own data better than the other's.
  const auto e = fit_exponential_square(pts);
  EXPECT_GT(e->rms_log_residual, 100.0 * f->rms_log_residual);
  EXPECT_FALSE(fit_power_divergence({{3.0, 5.0}, {3.5, 6.0}}));
  EXPECT_TRUE(std::isinf(power_divergence_size(truth, 5.2)));
}

TEST(CloggingStudyResults, PlotHasPointsAndBothFitsPerShape) {
  std::vector<SizePoint> pts;
  for (double x : {3.0, 3.5, 4.0}) pts.push_back({x, exponential_square_size({2.0, 0.3, 0.0}, x)});
  const sipdem::Plot p = clogging_plot(rows_of(pts));
  ASSERT_EQ(p.series.size(), 3u);
  EXPECT_EQ(p.series[0].id, "series-circle");
  EXPECT_EQ(p.series[0].x, (std::vector<double>{3.0, 3.5, 4.0}));
  EXPECT_EQ(p.series[1].id, "series-circle-exponential");
  EXPECT_NEAR(p.series[1].y.back(), pts.back().mean, 1e-9 * pts.back().mean);
  EXPECT_EQ(p.series[2].id, "series-circle-power");
  EXPECT_TRUE(p.log_y);
  const nlohmann::json j = clogging_fits_json(rows_of(pts));
  EXPECT_NEAR(j["shapes"][0]["exponential_square"]["B"].get<double>(), 0.3, 1e-12);
  EXPECT_TRUE(j["shapes"][0]["power_divergence"].is_object());
}

// Three widths leave the exponential form one spare width and the power law none: the
// power law then passes through every point, and the report says its rms tests nothing.
TEST(CloggingStudyResults, AFitWithNoSpareWidthIsMarked) {
  std::vector<SizePoint> pts;
  for (double x : {3.0, 3.5, 4.0})  // the middle point off the form, so that one spare width shows a residual
    pts.push_back({x, exponential_square_size({2.0, 0.3, 0.0}, x) * (x == 3.5 ? 1.5 : 1.0)});
  EXPECT_EQ(spare_widths(pts, kExponentialSquareParameters), 1);
  EXPECT_EQ(spare_widths(pts, kPowerDivergenceParameters), 0);
  const nlohmann::json j = clogging_fits_json(rows_of(pts));
  EXPECT_EQ(j["shapes"][0]["exponential_square"]["spare_widths"].get<int>(), 1);
  EXPECT_EQ(j["shapes"][0]["power_divergence"]["spare_widths"].get<int>(), 0);
  EXPECT_GT(j["shapes"][0]["exponential_square"]["rms_log_residual"].get<double>(), 0.05);
  // The fit row is the last row of the circle; its last cell, the power law's rms, alone is marked.
  const std::string md = clogging_markdown(rows_of(pts));
  const size_t row = md.rfind("| circle |");
  const std::string fit_row = md.substr(row, md.find('\n', row) - row);
  EXPECT_EQ(fit_row.find("(no spare width)"), fit_row.size() - std::string("(no spare width) |").size()) << fit_row;
  pts.push_back({4.5, exponential_square_size({2.0, 0.3, 0.0}, 4.5)});
  EXPECT_EQ(clogging_markdown(rows_of(pts)).find("(no spare width) |"), std::string::npos);
}

}  // namespace
