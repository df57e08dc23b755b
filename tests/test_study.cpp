// The study library: presets and their validation, the case list, study.toml round trip,
// reading a case's results back, aggregation over seeds, and the Beverloo fits against
// rates generated from known constants.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sipdem/study/beverloo.hpp"
#include "sipdem/study/beverloo_summary.hpp"
#include "sipdem/study/line_fit.hpp"
#include "sipdem/study/study_plan.hpp"
#include "sipdem/study/study_results.hpp"

#include "messages.hpp"

namespace {

using namespace sipdem::study;

using sipdem::any_mentions;

TEST(StudyPlan, PresetsCoverThePapersShapesAndAngles) {
  for (const std::string& p : preset_names()) {
    const auto s = preset_settings(StudyKind::roundness, p);
    ASSERT_TRUE(s) << p;
    EXPECT_EQ(s->shapes.size(), 8u);
    EXPECT_EQ(s->shapes.back(), "circle");
    EXPECT_EQ(s->base_angles, (std::vector<double>{65.0, 70.0, 75.0}));
    EXPECT_TRUE(validate(*s).empty()) << p;
  }
  EXPECT_LT(preset_settings(StudyKind::roundness, "quick")->count, preset_settings(StudyKind::roundness, "default")->count);
  EXPECT_EQ(preset_settings(StudyKind::roundness, "default")->count, 2000);
  EXPECT_FALSE(preset_settings(StudyKind::roundness, "fast"));
  const auto b = preset_settings(StudyKind::beverloo, "quick");
  EXPECT_EQ(b->shapes, std::vector<std::string>{"circle"});
  EXPECT_GE(b->orifices.size(), 5u);
}

TEST(StudyPlan, ValidationNamesTheOption) {
  StudySettings s = *preset_settings(StudyKind::roundness, "quick");
  s.shapes = {};
  EXPECT_TRUE(any_mentions(validate(s), "--shapes: the list is empty"));
  s.shapes = {"hexagon", "blob", "hexagon"};
  EXPECT_TRUE(any_mentions(validate(s), "\"blob\" is not a shape"));
  EXPECT_TRUE(any_mentions(validate(s), "listed twice"));
  s = *preset_settings(StudyKind::roundness, "quick");
  s.base_angles = {90.0};
  s.repeats = 0;
  s.model = "soft";
  s.sets = {"particles.count=10", "contact.friction=0.3"};
  const auto e = validate(s);
  EXPECT_TRUE(any_mentions(e, "--angles"));
  EXPECT_TRUE(any_mentions(e, "--repeats"));
  EXPECT_TRUE(any_mentions(e, "--model"));
  EXPECT_TRUE(any_mentions(e, "use --count"));
  EXPECT_EQ(e.size(), 4u);  // contact.friction is an ordinary override
}

TEST(StudyPlan, CasesSpanShapesAnglesAndSeedsWithTheirOverrides) {
  StudySettings s = *preset_settings(StudyKind::roundness, "quick");
  s.shapes = {"triangle", "circle"};
  s.repeats = 2;
  s.sets = {"contact.friction=0.3"};
  const auto cases = study_cases(s);
  ASSERT_EQ(cases.size(), 2u * 3u * 2u);
  EXPECT_EQ(cases.front().name, "triangle_a65_s1");
  EXPECT_EQ(cases.back().name, "circle_a75_s2");
  const auto has = [](const StudyCase& c, const std::string& set) {
    return std::find(c.sets.begin(), c.sets.end(), set) != c.sets.end();
  };
  EXPECT_TRUE(has(cases.front(), "particles.sides=3"));
  EXPECT_TRUE(has(cases.front(), "hopper.base_angle=65.0"));
  EXPECT_TRUE(has(cases.back(), "particles.shape=\"circle\""));
  EXPECT_TRUE(has(cases.back(), "simulation.seed=2"));
  EXPECT_EQ(cases.back().sets.back(), "contact.friction=0.3");  // the user's keys come last and win
  // The Beverloo study varies the orifice, so it is part of the name.
  EXPECT_EQ(study_cases(*preset_settings(StudyKind::beverloo, "quick")).front().name, "circle_a70_D20_s1");
}

TEST(StudyPlan, RectanglesOutlinesAndTheCrossCarryTheirCaseKeys) {
  StudySettings s = *preset_settings(StudyKind::roundness, "quick");
  s.shapes = {"rectangle:3", "/data/grains/grain.csv", "cross", "square"};
  s.base_angles = {70.0};
  s.repeats = 1;
  ASSERT_TRUE(validate(s).empty());
  const auto cases = study_cases(s);
  ASSERT_EQ(cases.size(), 4u);
  const auto has = [](const StudyCase& c, const std::string& set) {
    return std::find(c.sets.begin(), c.sets.end(), set) != c.sets.end();
  };
  EXPECT_EQ(cases[0].name, "rectangle:3_a70_s1");
  EXPECT_EQ(cases[0].sides, not_regular);
  EXPECT_TRUE(has(cases[0], "particles.shape=\"rectangle\""));
  EXPECT_TRUE(has(cases[0], "particles.aspect_ratio=3"));
  EXPECT_EQ(cases[1].name, "grain_a70_s1");  // a vertices file is named by its stem
  EXPECT_EQ(cases[1].shape, "grain");
  EXPECT_TRUE(has(cases[1], "particles.shape=\"vertices\""));
  EXPECT_TRUE(has(cases[1], "particles.vertices_file=\"/data/grains/grain.csv\""));
  EXPECT_EQ(cases[2].name, "cross_a70_s1");
  EXPECT_TRUE(has(cases[2], "particles.shape=\"vertices\""));
  EXPECT_EQ(std::count_if(cases[2].sets.begin(), cases[2].sets.end(),
                          [](const std::string& k) { return k.starts_with("particles.vertices=[[0.5,-1.5],"); }),
            1);
  EXPECT_EQ(cases[3].sides, 4);
  EXPECT_EQ(sides_cell(cases[0].sides), "");
  EXPECT_EQ(sides_cell(cases[3].sides), "4");
  // The aspect ratio is kept exactly; study.toml keeps every item as given.
  s.shapes = {"rectangle:2.75"};
  EXPECT_TRUE(has(study_cases(s).front(), "particles.aspect_ratio=2.75"));
  s.shapes = {"rectangle:3", "/data/grains/grain.csv", "cross"};
  EXPECT_EQ(parse_study_file(study_file_text(s), "study.toml").settings, s);
}

TEST(StudyPlan, BadShapeItemsAreRefused) {
  StudySettings s = *preset_settings(StudyKind::roundness, "quick");
  for (const std::string bad : {"rectangle:0.5", "rectangle:", "rectangle:3x", "rectangle:nan", "rectangle:inf",
                                 "grain.txt", ".csv", "rectangle"}) {
    s.shapes = {bad};
    EXPECT_TRUE(any_mentions(validate(s), "--shapes: \"" + bad + "\" is not a shape")) << bad;
  }
  // The same shape twice, however written: the case names would collide.
  s.shapes = {"rectangle:3", "rectangle:3.0"};
  EXPECT_TRUE(any_mentions(validate(s), "listed twice (as rectangle:3)"));
  s.shapes = {"a/grain.csv", "b/grain.csv"};
  EXPECT_TRUE(any_mentions(validate(s), "listed twice (as grain)"));
  // The study sets the shape's keys itself.
  s.shapes = {"square"};
  s.sets = {"particles.aspect_ratio=2.0", "particles.vertices_file=\"x.csv\""};
  EXPECT_EQ(validate(s).size(), 2u);
  EXPECT_TRUE(any_mentions(validate(s), "use --shapes instead"));
}

TEST(StudyPlan, StudyFileRoundTrips) {
  StudySettings s = *preset_settings(StudyKind::beverloo, "paper");
  s.sets = {"subspheres.placement=\"inset\""};
  const StudyFileRead r = parse_study_file(study_file_text(s), "study.toml");
  EXPECT_TRUE(r.errors.empty());
  EXPECT_EQ(r.settings, s);
}

TEST(StudyPlan, StudyFileErrorsNameTheKey) {
  const StudyFileRead r = parse_study_file("[study]\nkind = \"roundness\"\nrepeats = \"two\"\nspeed = 3\n", "s.toml");
  EXPECT_TRUE(any_mentions(r.errors, "s.toml:3: study.repeats: expected an integer"));
  EXPECT_TRUE(any_mentions(r.errors, "s.toml:4: study.speed: unknown key"));
  EXPECT_TRUE(any_mentions(r.errors, "study.shapes: missing"));
}

// series.csv rows: 100 particles, fraction discharged 0, 0.1, 0.3, 0.5, 0.9.
const std::string series =
    "t,phase,voidage,in_bed,discharged,orifice_voidage\n"
    "0.1,settle,0.20,100,0,0.30\n"
    "0.2,discharge,0.22,90,10,0.40\n"
    "0.3,discharge,0.24,70,30,0.50\n"
    "0.4,discharge,0.28,50,50,0.70\n"
    "0.5,discharge,0.40,10,90,0.90\n";

TEST(StudyResults, SteadyMeansAverageTheRowsBetween20And80Percent) {
  EXPECT_NEAR(*steady_mean(series, "voidage"), (0.24 + 0.28) / 2, 1e-12);
  EXPECT_NEAR(*steady_mean(series, "orifice_voidage"), (0.50 + 0.70) / 2, 1e-12);
  EXPECT_NEAR(*value_at_opening(series, "orifice_voidage"), 0.30, 1e-12);
  EXPECT_FALSE(steady_mean(series, "no_such_column"));
  EXPECT_FALSE(steady_mean(series, "voidage", 0.95, 1.0));
}

nlohmann::json summary(double flow, bool clogged) {
  return {{"inputs",
           {{"particles", {{"shape", "polygon"}, {"sides", 4}, {"density", 2500.0}}},
            {"hopper", {{"base_angle", 70.0}, {"orifice", 0.025}}}}},
          {"shape", {{"roundness", M_PI / 4}, {"equivalent_diameter", 2.877e-3}}},
          {"counts", {{"inserted", 100}, {"discharged", 100}, {"in_bed", 0}}},
          {"stop_reason", "empty"},
          {"clogged", clogged},
          {"voidage_at_opening", 0.2},
          {"flow_rate_particles_per_second", flow},
          {"flow_rate_kg_per_second_per_metre", flow * 0.01},
          {"time_to_50_percent", 0.3},
          {"time_to_90_percent", nullptr}};
}

TEST(StudyResults, CompleteSummaryIsRecognised) {
  EXPECT_TRUE(summary_is_complete(summary(100.0, false)));
  nlohmann::json partial = summary(100.0, false);
  partial.erase("counts");
  EXPECT_FALSE(summary_is_complete(partial));
  EXPECT_FALSE(summary_is_complete(nlohmann::json::array()));
}

TEST(StudyResults, AggregateGivesMeanAndSampleDeviationPerShapeAndAngle) {
  const std::vector<CaseResult> cases{case_result("", "square", summary(100.0, false), series),
                                      case_result("", "square", summary(110.0, true), series),
                                      case_result("", "square", summary(130.0, false), series)};
  const auto rows = aggregate(cases);
  ASSERT_EQ(rows.size(), 1u);
  const StudyRow& r = rows[0];
  EXPECT_EQ(r.repeats, 3);
  EXPECT_EQ(r.clogs, 1);
  EXPECT_EQ(r.sides, 4);
  EXPECT_NEAR(*r.flow_particles.mean, 340.0 / 3, 1e-9);
  EXPECT_NEAR(*r.flow_particles.sd, std::sqrt((std::pow(100 - 340.0 / 3, 2) + std::pow(110 - 340.0 / 3, 2) +
                                               std::pow(130 - 340.0 / 3, 2)) / 2),
              1e-9);
  EXPECT_FALSE(r.t90.mean);  // no case reached 90 %
  EXPECT_NEAR(*r.orifice_voidage_steady.mean, 0.6, 1e-12);
  const std::string csv = summary_csv(rows);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2);
  EXPECT_NE(csv.find("square,4,0.785398,70,0.025,"), std::string::npos);
  EXPECT_NE(summary_markdown(rows).find("| square | 4 | 0.785 | 70 | 3 | 113.3 ± 15.3 |"), std::string::npos);
}

TEST(StudyResults, EnvelopeColumnsAreAggregatedAndNamedByBasis) {
  const std::string both =
      "t,phase,voidage,in_bed,discharged,orifice_voidage,envelope_voidage,envelope_orifice_voidage\n"
      "0.1,settle,0.20,100,0,0.30,0.05,0.10\n"
      "0.3,discharge,0.24,70,30,0.50,0.08,0.35\n"
      "0.4,discharge,0.28,50,50,0.70,0.12,0.60\n";
  const auto rows = aggregate({case_result("", "square", summary(100.0, false), both)});
  EXPECT_NEAR(*rows[0].envelope_voidage_at_opening.mean, 0.05, 1e-12);
  EXPECT_NEAR(*rows[0].envelope_voidage_steady.mean, 0.10, 1e-12);
  EXPECT_NEAR(*rows[0].envelope_orifice_voidage_at_opening.mean, 0.10, 1e-12);
  EXPECT_NEAR(*rows[0].envelope_orifice_voidage_steady.mean, 0.475, 1e-12);
  const std::string md = summary_markdown(rows);
  EXPECT_NE(md.find("| voidage at opening (nominal A) |"), std::string::npos);
  EXPECT_NE(md.find("| orifice voidage, steady (envelope) |"), std::string::npos);
  EXPECT_NE(md.find("| 0.050 | 0.100 | 0.100 | 0.475 |"), std::string::npos) << md;
  EXPECT_NE(summary_csv(rows).find(",0.05,0.1,0.1,0.475\n"), std::string::npos) << summary_csv(rows);
}

TEST(StudyResults, MissingOrificeColumnLeavesItsCellsEmpty) {
  const std::string plain = "t,phase,voidage,in_bed,discharged\n0.1,settle,0.2,100,0\n0.3,discharge,0.24,70,30\n";
  const auto rows = aggregate({case_result("", "square", summary(100.0, false), plain)});
  EXPECT_FALSE(rows[0].orifice_voidage_steady.mean);
  EXPECT_EQ(summary_markdown(rows).find("orifice voidage"), std::string::npos);
  const std::string csv = summary_csv(rows);
  EXPECT_EQ(csv.substr(csv.size() - 3), ",,\n");
}

// Rates of the law with known C, k (n = 3/2), at phi = 0.8, rho = 2500.
std::vector<BeverlooPoint> law_points(double C, double k, double n, double d) {
  std::vector<BeverlooPoint> pts;
  for (double D : {0.020, 0.025, 0.030, 0.035, 0.040}) {
    const double rho_b = 0.8 * 2500.0;
    pts.push_back({D, beverloo_flow({C, k, n, 0.0}, D, d, rho_b), rho_b});
  }
  return pts;
}

// The nested scan of the fits finds a minimum of the residual to within its last cell, and
// the first of equal residuals wins; it never leaves the range it is given.
TEST(LineFit, ScanFindsTheLeastResidualInsideItsRange) {
  const auto line_at = [](double p) { return Line{p, 0.0, (p - 0.3) * (p - 0.3)}; };
  const ScannedLine s = least_squares_scan(line_at, 0.0, 1.0, 100, 4);
  EXPECT_NEAR(s.parameter, 0.3, 1e-7);
  EXPECT_EQ(s.line.slope, s.parameter);
  const ScannedLine edge = least_squares_scan(line_at, 0.5, 1.0, 100, 4);  // falls towards 0.3
  EXPECT_EQ(edge.parameter, 0.5);
  const ScannedLine flat = least_squares_scan([](double p) { return Line{p, 0.0, 1.0}; }, 0.2, 0.9, 10, 2);
  EXPECT_EQ(flat.parameter, 0.2);
}

TEST(Beverloo, FitRecoversCAndK) {
  const double d = 2.877e-3;
  const auto f = fit_beverloo(law_points(0.7, 1.4, 1.5, d), d);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->C, 0.7, 1e-9);
  EXPECT_NEAR(f->k, 1.4, 1e-9);
  EXPECT_LT(f->rms_relative_error, 1e-9);
  EXPECT_NEAR(beverloo_c(law_points(0.7, 1.4, 1.5, d)[2], d, 1.4), 0.7, 1e-9);
}

TEST(Beverloo, FreeExponentFitRecoversTheExponent) {
  const double d = 2.877e-3;
  const auto f = fit_beverloo_free_exponent(law_points(0.5, 1.2, 1.7, d), d);
  ASSERT_TRUE(f);
  // The k grid has a step of about 1e-5 after refinement; C, n follow it closely.
  EXPECT_NEAR(f->k, 1.2, 1e-3);
  EXPECT_NEAR(f->n, 1.7, 1e-3);
  EXPECT_NEAR(f->C, 0.5, 5e-3);
  EXPECT_LT(f->rms_relative_error, 1e-3);
}

TEST(Beverloo, FitsNeedEnoughWidths) {
  const double d = 2.877e-3;
  auto pts = law_points(0.7, 1.4, 1.5, d);
  pts.resize(2);
  EXPECT_TRUE(fit_beverloo(pts, d));
  EXPECT_FALSE(fit_beverloo_free_exponent(pts, d));
  pts.resize(1);
  EXPECT_FALSE(fit_beverloo(pts, d));
}

TEST(Beverloo, SummaryGroupsByShapeAndAngleAndFits) {
  const double d = 2.877e-3;
  std::vector<StudyRow> rows;
  for (const BeverlooPoint& p : law_points(0.7, 1.4, 1.5, d)) {
    StudyRow r;
    r.shape = "circle";
    r.base_angle = 70.0;
    r.orifice = p.orifice;
    r.equivalent_diameter = d;
    r.density = 2500.0;
    r.flow_kg.mean = p.flow;
    r.voidage_at_opening.mean = 0.2;
    rows.push_back(r);
  }
  const auto j = beverloo_summary(rows);
  ASSERT_EQ(j["groups"].size(), 1u);
  EXPECT_EQ(j["groups"][0]["points"].size(), 5u);
  EXPECT_NEAR(j["groups"][0]["fit"]["C"].get<double>(), 0.7, 1e-9);
  EXPECT_NEAR(j["groups"][0]["fit"]["k"].get<double>(), 1.4, 1e-9);
}

}  // namespace
