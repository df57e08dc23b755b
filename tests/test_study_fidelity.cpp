// The fidelity study: its plan (cases and probes per configuration, with the keys that
// select each), the checks of its options, and its findings on synthetic rows whose
// effects and shares are computed by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sipdem/study/fidelity.hpp"
#include "sipdem/study/study_plan.hpp"
#include "sipdem/study/study_results.hpp"

#include "messages.hpp"

namespace {

using namespace sipdem::study;

using sipdem::any_mentions;

bool has(const std::vector<std::string>& sets, const std::string& set) {
  return std::find(sets.begin(), sets.end(), set) != sets.end();
}

StudySettings fidelity(const std::string& preset = "quick") { return *preset_settings(StudyKind::fidelity, preset); }

TEST(FidelityPlan, PresetsAreTheRoundnessMatrixUnderFourConfigurations) {
  for (const std::string& p : preset_names()) {
    const StudySettings s = fidelity(p), r = *preset_settings(StudyKind::roundness, p);
    EXPECT_EQ(s.shapes, r.shapes);
    EXPECT_EQ(s.base_angles, r.base_angles);
    EXPECT_EQ(s.orifices, r.orifices);
    EXPECT_EQ(s.count, r.count);
    EXPECT_EQ(s.repeats, r.repeats);
    EXPECT_EQ(s.configurations, (std::vector<std::string>{"paper", "paper-rigid", "fair", "spheropolygon"}));
    EXPECT_TRUE(s.model.empty());
    EXPECT_TRUE(validate(s).empty()) << p;
    EXPECT_EQ(study_cases(s).size(), 4 * study_cases(r).size());
  }
}

TEST(FidelityPlan, EachConfigurationsCasesCarryItsKeysAndName) {
  StudySettings s = fidelity();
  s.shapes = {"hexagon", "circle"};
  s.base_angles = {70.0};
  s.repeats = 1;
  s.sets = {"contact.friction=0.3"};
  const auto cases = study_cases(s);
  ASSERT_EQ(cases.size(), 4u * 2u);
  const auto find = [&](const std::string& name) {
    const auto it = std::find_if(cases.begin(), cases.end(), [&](const StudyCase& c) { return c.name == name; });
    EXPECT_NE(it, cases.end()) << name;
    return *it;
  };
  const StudyCase paper = find("paper/hexagon_a70_s1"), rigid = find("paper-rigid/hexagon_a70_s1"),
                  fair = find("fair/circle_a70_s1"), sphero = find("spheropolygon/hexagon_a70_s1");
  EXPECT_EQ(paper.configuration, "paper");
  EXPECT_TRUE(has(paper.sets, "subspheres.model=\"siphpm\""));
  EXPECT_TRUE(has(paper.sets, "subspheres.placement=\"on_border\""));
  EXPECT_TRUE(has(paper.sets, "contact.damping=\"per_subsphere_pair\""));
  EXPECT_TRUE(has(rigid.sets, "subspheres.model=\"rigid\""));
  EXPECT_TRUE(has(rigid.sets, "subspheres.placement=\"on_border\""));
  EXPECT_TRUE(has(rigid.sets, "contact.damping=\"per_subsphere_pair\""));
  EXPECT_TRUE(has(fair.sets, "subspheres.model=\"rigid\""));
  EXPECT_TRUE(has(fair.sets, "subspheres.placement=\"equal_area\""));
  EXPECT_TRUE(has(fair.sets, "subspheres.circle=\"ring\""));
  EXPECT_TRUE(has(fair.sets, "contact.damping=\"per_host_pair\""));
  EXPECT_TRUE(has(fair.sets, "particles.shape=\"circle\""));
  EXPECT_TRUE(has(sphero.sets, "particles.representation=\"spheropolygon\""));
  EXPECT_TRUE(has(sphero.sets, "particles.sides=6"));
  for (const StudyCase& c : cases) {
    EXPECT_EQ(c.name.substr(0, c.configuration.size() + 1), c.configuration + "/");
    EXPECT_EQ(c.sets.back(), "contact.friction=0.3");  // the user's keys come last
    // The study's --model is not a key of any fidelity case: the configurations set it.
    EXPECT_EQ(std::count_if(c.sets.begin(), c.sets.end(),
                            [](const std::string& k) { return k.rfind("subspheres.model=", 0) == 0; }),
              c.configuration == "spheropolygon" ? 0 : 1);
  }
  // A roundness study's cases keep their names and have no configuration.
  StudySettings r = *preset_settings(StudyKind::roundness, "quick");
  EXPECT_EQ(study_cases(r).front().name, "triangle_a65_s1");
  EXPECT_TRUE(study_cases(r).front().configuration.empty());
  EXPECT_TRUE(study_probes(r).empty());
}

TEST(FidelityPlan, OneProbePerConfigurationAndShapeOnTheParticleKeys) {
  StudySettings s = fidelity();
  s.shapes = {"triangle", "circle"};
  s.configurations = {"fair", "paper"};
  s.sets = {"contact.restitution=0.3"};
  const auto probes = study_probes(s);
  ASSERT_EQ(probes.size(), 4u);
  EXPECT_EQ(probes[0].name, "fair/triangle");
  EXPECT_EQ(probes[3].name, "paper/circle");
  EXPECT_EQ(probes[0].sides, 3);
  EXPECT_TRUE(has(probes[0].sets, "particles.sides=3"));
  EXPECT_TRUE(has(probes[0].sets, "subspheres.placement=\"equal_area\""));
  EXPECT_TRUE(has(probes[3].sets, "subspheres.model=\"siphpm\""));
  EXPECT_EQ(probes[3].sets.back(), "contact.restitution=0.3");
  for (const StudyProbe& p : probes)
    for (const std::string& set : p.sets)
      for (const char* key : {"particles.count=", "hopper.base_angle=", "hopper.orifice=", "simulation.seed="})
        EXPECT_NE(set.rfind(key, 0), 0u) << p.name << ": " << set;
}

TEST(FidelityPlan, ModelAndConfigurationKeysAreRefused) {
  StudySettings s = fidelity();
  s.model = "rigid";
  auto e = validate(s);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(any_mentions(e, "--model: the fidelity study sets subspheres.model in each configuration"));
  s = fidelity();
  s.sets = {"subspheres.placement=\"inset\"", "contact.damping=\"per_host_pair\"", "subspheres.model=\"rigid\"",
            "particles.representation=\"subspheres\"", "contact.friction=0.2"};
  e = validate(s);
  EXPECT_EQ(e.size(), 4u);
  EXPECT_TRUE(any_mentions(e, "--set subspheres.placement=\"inset\": the study sets subspheres.placement for every "
                              "case; use --configurations instead"));
  EXPECT_TRUE(any_mentions(e, "--set subspheres.model=\"rigid\": the study sets subspheres.model for every case; use "
                              "--configurations instead"));
  // A roundness study has no configurations.
  StudySettings r = *preset_settings(StudyKind::roundness, "quick");
  r.configurations = {"fair"};
  EXPECT_TRUE(any_mentions(validate(r), "--configurations: only `sipdem study fidelity`"));
}

TEST(FidelityPlan, BadConfigurationsNameTheOptionAndTheAllowedValues) {
  StudySettings s = fidelity();
  s.configurations = {"paper", "smooth", "paper"};
  const auto e = validate(s);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0], "--configurations: \"smooth\" is not a configuration; expected one or more of "
                  "paper,paper-rigid,fair,spheropolygon");
  EXPECT_TRUE(any_mentions(e, "--configurations: \"paper\" is listed twice"));
  s.configurations = {};
  EXPECT_TRUE(any_mentions(validate(s), "--configurations: the list is empty; expected one or more of "
                                        "paper,paper-rigid,fair,spheropolygon"));
}

TEST(FidelityPlan, StudyFileRoundTripsWithConfigurationsInsteadOfModel) {
  StudySettings s = fidelity("paper");
  s.configurations = {"paper-rigid", "fair"};
  const std::string text = study_file_text(s);
  EXPECT_EQ(text.find("model"), std::string::npos);
  const StudyFileRead r = parse_study_file(text, "study.toml");
  EXPECT_TRUE(r.errors.empty());
  EXPECT_EQ(r.settings, s);
  const StudyFileRead bad = parse_study_file(
      "[study]\nkind = \"fidelity\"\npreset = \"quick\"\nshapes = [\"circle\"]\nbase_angles = [70.0]\norifices = "
      "[0.04]\nrepeats = 1\ncount = 30\nmodel = \"rigid\"\nset = []\n",
      "s.toml");
  EXPECT_TRUE(any_mentions(bad.errors, "study.configurations: missing"));
  EXPECT_TRUE(any_mentions(bad.errors, "s.toml:9: study.model: unknown key"));
}

// --- findings on synthetic rows -------------------------------------------------------

// Two seeds per row, at mean -+ half_range: sd = half_range sqrt(2). The roundness 4 pi A / P^2
// of a regular n-gon is pi / (n tan(pi / n)).
void add(std::vector<CaseResult>& cases, const std::string& configuration, const std::string& shape, int sides,
         double mean, double half_range = 1.0) {
  for (double d : {-half_range, half_range}) {
    CaseResult c;
    c.configuration = configuration;
    c.shape = shape;
    c.sides = sides;
    c.roundness = sides == 0 ? 1.0 : std::numbers::pi / (sides * std::tan(std::numbers::pi / sides));
    c.base_angle = 70.0;
    c.orifice = 0.04;
    c.flow_particles = mean + d;
    cases.push_back(c);
  }
}

// Mean flow rates (particles/s) of triangle, square, decagon, circle per configuration.
std::vector<CaseResult> synthetic(bool fair_circle = true) {
  std::vector<CaseResult> c;
  const auto four = [&](const std::string& conf, double t, double s, double d, double o, double o_half) {
    add(c, conf, "triangle", 3, t);
    add(c, conf, "square", 4, s);
    add(c, conf, "decagon", 10, d);
    if (conf != "fair" || fair_circle) add(c, conf, "circle", 0, o, o_half);
  };
  four("paper", 100, 110, 120, 180, 1.0);
  four("paper-rigid", 100, 105, 125, 170, 1.0);
  four("fair", 120, 115, 140, 150, 1.0);
  four("spheropolygon", 130, 140, 155, 150, 5.0);
  return c;
}

const ShapeEffect& effect(const FidelityFindings& f, const std::string& name) {
  const auto it = std::find_if(f.effects.begin(), f.effects.end(), [&](const ShapeEffect& e) { return e.effect == name; });
  EXPECT_NE(it, f.effects.end()) << name;
  return *it;
}

TEST(FidelityFindings, AnEffectHoldsWhereEveryConfigurationShowsItsSign) {
  // Configurations in any order are judged in the study's order, paper first.
  const auto f = fidelity_findings(aggregate(synthetic()), {"fair", "spheropolygon", "paper", "paper-rigid"});
  EXPECT_EQ(f.configurations, (std::vector<std::string>{"paper", "paper-rigid", "fair", "spheropolygon"}));
  ASSERT_EQ(f.effects.size(), 4u);

  const ShapeEffect& cd = effect(f, "flow(circle) - flow(decagon)");
  ASSERT_EQ(cd.values.size(), 4u);
  EXPECT_NEAR(*cd.values[0], 60.0, 1e-9);
  EXPECT_NEAR(*cd.values[3], -5.0, 1e-9);
  EXPECT_FALSE(cd.holds);
  EXPECT_EQ(cd.differing, std::vector<std::string>{"spheropolygon"});
  // Spread: 2 sqrt(sd_a^2/2 + sd_b^2/2) with sd = half range sqrt(2): 2 sqrt(5^2 + 1^2).
  EXPECT_NEAR(*cd.spread[3], 2.0 * std::sqrt(26.0), 1e-9);
  EXPECT_EQ(cd.within_spread, std::vector<std::string>{"spheropolygon"});

  const ShapeEffect& ct = effect(f, "flow(circle) - flow(triangle)");
  EXPECT_TRUE(ct.holds);
  EXPECT_TRUE(ct.differing.empty());
  EXPECT_TRUE(ct.within_spread.empty());  // 20 > 2 sqrt(26) in the spheropolygon

  const ShapeEffect& st = effect(f, "flow(square) - flow(triangle)");
  EXPECT_FALSE(st.holds);
  EXPECT_EQ(st.differing, std::vector<std::string>{"fair"});
  EXPECT_NEAR(*st.values[2], -5.0, 1e-9);

  // Spearman over (triangle, square, decagon, circle): paper and paper-rigid rise at every
  // step (1); fair and the spheropolygon swap one neighbouring pair: 1 - 6 * 2 / (4 * 15).
  const ShapeEffect& rank = effect(f, "rank correlation of flow rate with roundness");
  EXPECT_NEAR(*rank.values[0], 1.0, 1e-12);
  EXPECT_NEAR(*rank.values[1], 1.0, 1e-12);
  EXPECT_NEAR(*rank.values[2], 0.8, 1e-12);
  EXPECT_NEAR(*rank.values[3], 0.8, 1e-12);
  EXPECT_TRUE(rank.holds);
}

TEST(FidelityFindings, SharesOfThePaperEffectAddUpToOne) {
  const auto f = fidelity_findings(aggregate(synthetic()), {"paper", "paper-rigid", "fair", "spheropolygon"});
  ASSERT_EQ(f.shares.size(), 2u);
  const RoundnessShare& ct = f.shares[0];
  EXPECT_EQ(ct.ratio, "circle/triangle");
  EXPECT_NEAR(*ct.ratios[0], 1.8, 1e-12);
  EXPECT_NEAR(*ct.ratios[3], 150.0 / 130.0, 1e-12);
  ASSERT_EQ(ct.steps.size(), 3u);
  // E = ratio - 1: 0.8, 0.7, 0.25, 0.153846.
  EXPECT_EQ(ct.steps[0].from, "paper");
  EXPECT_EQ(ct.steps[0].to, "paper-rigid");
  EXPECT_NEAR(*ct.steps[0].change, 0.1, 1e-12);
  EXPECT_NEAR(*ct.steps[0].share, 0.125, 1e-12);
  EXPECT_NEAR(*ct.steps[1].share, 0.5625, 1e-12);
  EXPECT_NEAR(*ct.steps[2].share, (0.25 - 20.0 / 130.0) / 0.8, 1e-12);
  EXPECT_NEAR(*ct.remaining, (20.0 / 130.0) / 0.8, 1e-12);
  double sum = *ct.remaining;
  for (const auto& s : ct.steps) sum += *s.share;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NE(ct.steps[0].removes.find("siphpm skin"), std::string::npos);
  EXPECT_NE(ct.steps[2].removes.find("bumps"), std::string::npos);

  const RoundnessShare& cd = f.shares[1];
  EXPECT_EQ(cd.ratio, "circle/decagon");
  EXPECT_NEAR(*cd.steps[1].share, (0.36 - 10.0 / 140.0) / 0.5, 1e-12);
  EXPECT_NEAR(*cd.remaining, (150.0 / 155.0 - 1.0) / 0.5, 1e-12);  // negative: the reference reverses it
}

TEST(FidelityFindings, AStepOverAConfigurationLeftOutNamesBothRemovals) {
  const auto f = fidelity_findings(aggregate(synthetic()), {"paper", "fair"});
  const RoundnessShare& ct = f.shares[0];
  ASSERT_EQ(ct.steps.size(), 1u);
  EXPECT_NEAR(*ct.steps[0].share, (0.8 - 0.25) / 0.8, 1e-12);
  EXPECT_NE(ct.steps[0].removes.find("siphpm skin"), std::string::npos);
  EXPECT_NE(ct.steps[0].removes.find("equal_area"), std::string::npos);
  // Without the paper configuration there is no share, only ratios and changes.
  const auto g = fidelity_findings(aggregate(synthetic()), {"paper-rigid", "fair"});
  EXPECT_NEAR(*g.shares[0].steps[0].change, 0.45, 1e-12);
  EXPECT_FALSE(g.shares[0].steps[0].share);
  EXPECT_FALSE(g.shares[0].remaining);
}

TEST(FidelityFindings, ASmallerSeriesComparesTheCircleWithItsPolygons) {
  std::vector<CaseResult> c;
  add(c, "paper", "square", 4, 100);
  add(c, "paper", "circle", 0, 150);
  add(c, "fair", "square", 4, 120);
  add(c, "fair", "circle", 0, 132);
  const auto f = fidelity_findings(aggregate(c), {"paper", "fair"});
  ASSERT_EQ(f.effects.size(), 2u);  // the rank correlation (unmeasured: two shapes) and circle - square
  EXPECT_FALSE(f.effects[0].values[0]);
  EXPECT_EQ(f.effects[1].effect, "flow(circle) - flow(square)");
  EXPECT_TRUE(f.effects[1].holds);
  ASSERT_EQ(f.shares.size(), 1u);
  EXPECT_EQ(f.shares[0].ratio, "circle/square");
  EXPECT_NEAR(*f.shares[0].steps[0].share, (0.5 - 0.1) / 0.5, 1e-12);
}

TEST(FidelityFindings, AMissingRowLeavesTheEffectUnjudgedThere) {
  const auto f = fidelity_findings(aggregate(synthetic(false)), {"paper", "paper-rigid", "fair", "spheropolygon"});
  const ShapeEffect& ct = effect(f, "flow(circle) - flow(triangle)");
  EXPECT_FALSE(ct.values[2]);
  EXPECT_FALSE(ct.holds);
  EXPECT_EQ(ct.missing, std::vector<std::string>{"fair"});
  EXPECT_FALSE(f.shares[0].steps[1].change);  // paper-rigid -> fair
  EXPECT_FALSE(f.shares[0].steps[2].change);  // fair -> spheropolygon
  EXPECT_TRUE(f.shares[0].steps[0].share);
}

TEST(FidelityTables, SummaryHasOneRowPerConfigurationShapeAndAngleWithTheProbe) {
  const auto rows = aggregate(synthetic());
  ASSERT_EQ(rows.size(), 16u);
  const nlohmann::json probe = {{"settings", {{"area", 6.5e-6}}},
                                {"face_restitution", 0.187},
                                {"corner_restitution", 0.5},
                                {"face_on_face_onset_deg", 36.6},
                                {"onset_mode", "tip"},
                                {"envelope_area", 6.5e-6 * 1.298}};
  const ProbeFigures p = probe_figures(probe);
  EXPECT_NEAR(*p.envelope_area_over_a, 1.298, 1e-12);
  EXPECT_EQ(p.onset_mode, "tip");
  EXPECT_FALSE(probe_figures(nlohmann::json::object()).face_restitution);
  const std::string csv = fidelity_summary_csv(rows, {{"paper/square", p}});
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 17);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "configuration," + summary_csv_header() +
                ",face_restitution,corner_restitution,face_on_face_onset_deg,onset_mode,envelope_area_over_A");
  EXPECT_NE(csv.find("\npaper,square,4,"), std::string::npos);
  EXPECT_NE(csv.find(",0.187,0.5,36.6,tip,1.298\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nfair,square,4,"), std::string::npos);
  const std::string md = fidelity_summary_markdown(rows, {{"paper/square", p}}, {"paper", "fair"});
  EXPECT_NE(md.find("## fair"), std::string::npos);
  EXPECT_EQ(md.find("## spheropolygon"), std::string::npos);
  EXPECT_NE(md.find("| square | 0.187 | 0.500 | 36.6 | tip | 1.298 |"), std::string::npos) << md;
}

}  // namespace
