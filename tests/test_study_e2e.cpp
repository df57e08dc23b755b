// End to end: the quick roundness study (reduced to one seed and 150 particles to fit
// CI), and the same reduced study with --jobs 1 and with 2 MPI ranks. The studies are
// CTest fixtures (tests/CMakeLists.txt); these tests read what they wrote.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

const fs::path quick = fs::path(SIPDEM_STUDY_E2E_DIR) / "quick";

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p, std::vector<std::string>& header) {
  std::stringstream in(read_text(p));
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    if (!s.empty() && s.back() == ',') out.emplace_back();
    return out;
  };
  std::string line;
  std::getline(in, line);
  header = split(line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) rows.push_back(split(line));
  return rows;
}

size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<size_t>(it - header.begin());
}

TEST(QuickStudy, EveryCaseHasACompleteSummary) {
  std::vector<std::string> h;
  const auto cases = read_csv(quick / "cases.csv", h);
  ASSERT_EQ(cases.size(), 8u * 3u);  // 8 shapes x 3 base angles x 1 seed
  for (const auto& c : cases) {
    EXPECT_EQ(c[column(h, "status")], "finished") << c[0];
    const auto s = nlohmann::json::parse(read_text(quick / "cases" / c[0] / "summary.json"));
    EXPECT_EQ(s["counts"]["inserted"].get<int>(), 150) << c[0];
    EXPECT_EQ(s["counts"]["discharged"].get<int>() + s["counts"]["in_bed"].get<int>(), 150) << c[0];
    EXPECT_EQ(s["inputs"]["particles"]["sides"].get<int>(), std::stoi(c[column(h, "sides")])) << c[0];
    EXPECT_DOUBLE_EQ(s["inputs"]["hopper"]["base_angle"].get<double>(), std::stod(c[column(h, "base_angle")]));
  }
}

TEST(QuickStudy, SummaryHasOneRowPerShapeAndAngleWithPositiveFlowRates) {
  std::vector<std::string> h;
  const auto rows = read_csv(quick / "summary.csv", h);
  ASSERT_EQ(rows.size(), 24u);
  std::set<std::pair<std::string, std::string>> keys;
  for (const auto& r : rows) {
    ASSERT_EQ(r.size(), h.size());
    keys.insert({r[column(h, "shape")], r[column(h, "base_angle")]});
    EXPECT_EQ(r[column(h, "repeats")], "1");
    EXPECT_GT(std::stod(r[column(h, "flow_rate_particles_per_second_mean")]), 0.0) << r[0];
    EXPECT_GT(std::stod(r[column(h, "flow_rate_kg_per_second_per_metre_mean")]), 0.0) << r[0];
    const double roundness = std::stod(r[column(h, "roundness")]);
    EXPECT_GT(roundness, 0.6);
    EXPECT_LE(roundness, 1.0);
    const double voidage = std::stod(r[column(h, "voidage_at_opening_mean")]);
    EXPECT_GT(voidage, 0.0);
    EXPECT_LT(voidage, 1.0);
  }
  EXPECT_EQ(keys.size(), 24u);
}

double flow_rate(const std::vector<std::string>& h, const std::vector<std::string>& row) {
  return std::stod(row[column(h, "flow_rate_particles_per_second_mean")]);
}

// Spearman's rank correlation of two samples without ties.
double rank_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const auto ranks = [](const std::vector<double>& x) {
    std::vector<size_t> order(x.size());
    for (size_t i = 0; i < x.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t i, size_t j) { return x[i] < x[j]; });
    std::vector<double> r(x.size());
    for (size_t k = 0; k < order.size(); ++k) r[order[k]] = static_cast<double>(k);
    return r;
  };
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size());
  double d2 = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d2 += (ra[i] - rb[i]) * (ra[i] - rb[i]);
  return 1.0 - 6.0 * d2 / (n * (n * n - 1.0));
}

// The roundness effect the study exists to show: circles discharge faster than the mean of
// the polygons at every base angle and fastest of all shapes averaged over the angles, and that
// average rises with roundness (positive rank correlation over the eight shapes). Over seeds
// the 300 grains of the small hopper scatter their flow rate by about a tenth
// (test_end_to_end.cpp), as much as the gaps between the roundest shapes at one angle, so
// their order at one angle is not asserted from one seed of 150 grains.
TEST(QuickStudy, CirclesAreFastestAndFlowRateRisesWithRoundness) {
  std::vector<std::string> h;
  const auto rows = read_csv(quick / "summary.csv", h);
  std::map<std::string, std::vector<const std::vector<std::string>*>> by_angle;
  std::map<std::string, double> mean_flow, roundness;
  for (const auto& r : rows) {
    by_angle[r[column(h, "base_angle")]].push_back(&r);
    mean_flow[r[column(h, "shape")]] += flow_rate(h, r) / 3.0;
    roundness[r[column(h, "shape")]] = std::stod(r[column(h, "roundness")]);
  }
  ASSERT_EQ(by_angle.size(), 3u);
  for (const auto& [angle, group] : by_angle) {
    double circle = 0.0, polygons = 0.0;
    for (const auto* r : group) {
      if ((*r)[column(h, "shape")] == "circle") circle = flow_rate(h, *r);
      else polygons += flow_rate(h, *r) / static_cast<double>(group.size() - 1);
    }
    EXPECT_GT(circle, polygons) << "base angle " << angle;
  }
  const auto fastest = std::max_element(mean_flow.begin(), mean_flow.end(),
                                        [](const auto& a, const auto& b) { return a.second < b.second; });
  EXPECT_EQ(fastest->first, "circle");
  std::vector<double> flow, round;
  for (const auto& [shape, w] : mean_flow) {
    flow.push_back(w);
    round.push_back(roundness[shape]);
  }
  EXPECT_GT(rank_correlation(round, flow), 0.0);
}

// The vertices of the line of one plotted series in an SVG that scripts/study_plots.py
// wrote: the first path of the group with id `id` (series_id there).
std::vector<std::pair<double, double>> svg_series(const std::string& svg, const std::string& id) {
  const size_t group = svg.find("<g id=\"" + id + "\"");
  if (group == std::string::npos) return {};
  const size_t d = svg.find(" d=\"", group);
  const std::string path = svg.substr(d + 4, svg.find('"', d + 4) - d - 4);
  std::vector<std::pair<double, double>> points;
  const std::regex vertex(R"([ML] ([-0-9.]+) ([-0-9.]+))");
  for (auto it = std::sregex_iterator(path.begin(), path.end(), vertex); it != std::sregex_iterator(); ++it)
    points.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  return points;
}

// Each base angle's line in the flow-rate plot has one point per shape, placed in the
// order of the table's flow rates (SVG y grows downwards).
TEST(QuickStudy, FlowRatePlotHoldsEveryAnglesSeries) {
  std::vector<std::string> h;
  const auto rows = read_csv(quick / "summary.csv", h);
  const std::string svg = read_text(quick / "plots/flow_rate_vs_sides.svg");
  for (const char* angle : {"65", "70", "75"}) {
    const auto points = svg_series(svg, std::string("series-") + angle);
    std::vector<std::pair<int, double>> table;  // (x position: sides, circle last; flow rate)
    for (const auto& r : rows)
      if (r[column(h, "base_angle")] == angle) {
        const int sides = std::stoi(r[column(h, "sides")]);
        table.emplace_back(sides == 0 ? 1000 : sides, flow_rate(h, r));
      }
    std::sort(table.begin(), table.end());
    ASSERT_EQ(points.size(), table.size()) << "base angle " << angle;
    for (size_t i = 0; i < table.size(); ++i)
      for (size_t j = 0; j < table.size(); ++j)
        if (table[i].second > table[j].second) {
          EXPECT_LT(points[i].second, points[j].second) << "base angle " << angle << ", points " << i << ", " << j;
        }
  }
}

// One discharge curve per shape and base angle, rising from 0 to 1 (y decreasing in SVG).
TEST(QuickStudy, DischargePlotHoldsACurvePerShapeAndAngle) {
  const std::string svg = read_text(quick / "plots/discharge_fraction.svg");
  for (const char* angle : {"65", "70", "75"})
    for (const char* shape : {"triangle", "square", "pentagon", "hexagon", "heptagon", "octagon", "decagon", "circle"}) {
      const auto curve = svg_series(svg, std::string("series-") + angle + "-" + shape);
      ASSERT_GT(curve.size(), 20u) << angle << " " << shape;
      EXPECT_GT(curve.front().second, curve.back().second) << angle << " " << shape;
      for (size_t i = 1; i < curve.size(); ++i) EXPECT_LE(curve[i].second, curve[i - 1].second + 1e-6);
    }
}

TEST(QuickStudy, PlotsAndReportExist) {
  for (const char* f : {"summary.md", "study.toml", "beverloo.json", "report.md", "report.html",
                        "plots/discharge_fraction.png", "plots/discharge_fraction.svg", "plots/flow_rate_vs_sides.png",
                        "plots/flow_rate_vs_sides.svg", "plots/voidage_vs_sides.png", "plots/voidage_vs_sides.svg"}) {
    ASSERT_TRUE(fs::exists(quick / f)) << f;
    EXPECT_GT(fs::file_size(quick / f), 100u) << f;
  }
  const std::string html = read_text(quick / "report.html");
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);  // opens without its files
  EXPECT_NE(read_text(quick / "report.md").find("Beverloo"), std::string::npos);
}

// The fidelity study of two configurations (paper-rigid, fair), a square and a circle.
TEST(FidelityStudy, OneRowPerConfigurationShapeAndAngleWithItsProbe) {
  const fs::path dir = fs::path(SIPDEM_STUDY_E2E_DIR) / "fidelity";
  for (const char* f : {"summary.md", "study.toml", "fidelity.json", "report.md", "report.html",
                        "plots/flow_rate_vs_sides_by_configuration.png", "plots/probe_vs_sides_by_configuration.png",
                        "probe/paper-rigid/square.json", "probe/fair/circle.json",
                        "cases/fair/square_a70_s1/summary.json"}) {
    ASSERT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_GT(fs::file_size(dir / f), 100u) << f;
  }
  std::vector<std::string> h;
  const auto rows = read_csv(dir / "summary.csv", h);
  ASSERT_EQ(rows.size(), 4u);
  std::set<std::pair<std::string, std::string>> keys;
  for (const auto& r : rows) {
    ASSERT_EQ(r.size(), h.size());
    keys.insert({r[column(h, "configuration")], r[column(h, "shape")]});
    EXPECT_GT(std::stod(r[column(h, "flow_rate_particles_per_second_mean")]), 0.0) << r[0];
    const double face = std::stod(r[column(h, "face_restitution")]);
    EXPECT_GT(face, 0.0);
    EXPECT_LT(face, 1.0);
    const double envelope = std::stod(r[column(h, "envelope_area_over_A")]);
    // on_border polygons are larger than A; equal_area covers and the disc are A
    if (r[column(h, "configuration")] == "paper-rigid" && r[column(h, "shape")] == "square")
      EXPECT_GT(envelope, 1.2);
    else
      EXPECT_NEAR(envelope, 1.0, 1e-6) << r[0] << " " << r[1];
  }
  EXPECT_EQ(keys, (std::set<std::pair<std::string, std::string>>{
                      {"paper-rigid", "square"}, {"paper-rigid", "circle"}, {"fair", "square"}, {"fair", "circle"}}));
  const auto found = nlohmann::json::parse(read_text(dir / "fidelity.json"));
  ASSERT_EQ(found["configurations"].size(), 2u);
  EXPECT_EQ(found["configurations"][0]["name"], "paper-rigid");
  ASSERT_EQ(found["shares"].size(), 1u);
  EXPECT_EQ(found["shares"][0]["ratio"], "circle/square");
  EXPECT_NE(read_text(dir / "report.md").find("Shape effects in every configuration"), std::string::npos);
}

TEST(MpiStudy, TwoRanksGiveTheSameSummaryAsOneJob) {
#ifndef SIPDEM_STUDY_MPI
  GTEST_SKIP() << "sipdem was built without MPI";
#endif
  const fs::path one = fs::path(SIPDEM_STUDY_E2E_DIR) / "jobs1", mpi = fs::path(SIPDEM_STUDY_E2E_DIR) / "mpi";
  const std::string a = read_text(one / "summary.csv"), b = read_text(mpi / "summary.csv");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_EQ(nlohmann::json::parse(read_text(mpi / "study_run.json"))["ranks"].get<int>(), 2);
}

// The reduced clogging study: discs at 3 and 3.5 d_eq, 2 avalanches per case.
TEST(CloggingStudy, TableAgreesWithTheRunsAndTheFitPassesThroughBothWidths) {
  const fs::path dir = fs::path(SIPDEM_STUDY_E2E_DIR) / "clogging";
  std::vector<std::string> h, ch;
  const auto rows = read_csv(dir / "clogging.csv", h);
  const auto cases = read_csv(dir / "cases.csv", ch);  // in the order of clogging.csv's case rows
  ASSERT_EQ(rows.size(), 4u);  // 2 cases, 2 pooled rows
  ASSERT_EQ(cases.size(), 2u);
  std::vector<double> x, mean;
  for (size_t i = 0; i < 2; ++i) {
    const auto& r = rows[i];
    EXPECT_EQ(r[column(h, "level")], "case");
    EXPECT_EQ(r[column(h, "avalanches")], "2");
    EXPECT_EQ(cases[i][column(ch, "status")], "finished");
    const std::string name = cases[i][0];
    const auto s = nlohmann::json::parse(read_text(dir / "cases" / name / "summary.json"));
    EXPECT_DOUBLE_EQ(s["inputs"]["hopper"]["base_angle"].get<double>(), 0.0);
    EXPECT_TRUE(s["inputs"]["hopper"]["refill"].get<bool>());
    EXPECT_EQ(s["clogging"]["avalanches"].get<int>(), 2);
    EXPECT_NEAR(s["clogging"]["mean_avalanche_size"].get<double>(), std::stod(r[column(h, "mean_avalanche_size")]),
                1e-5 * s["clogging"]["mean_avalanche_size"].get<double>());
    EXPECT_GE(std::stod(r[column(h, "mean_avalanche_size")]), 1.0);
    x.push_back(std::stod(r[column(h, "D_over_d")]));
    mean.push_back(std::stod(rows[i + 2][column(h, "mean_avalanche_size")]));
    EXPECT_EQ(rows[i + 2][column(h, "level")], "mean");
  }
  EXPECT_NEAR(x[0], 3.0, 1e-5);
  EXPECT_NEAR(x[1], 3.5, 1e-5);
  // Two widths: the exponential-in-D^2 form passes through both; the power law needs three.
  const auto j = nlohmann::json::parse(read_text(dir / "clogging.json"));
  const auto& fit = j["shapes"][0]["exponential_square"];
  for (size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(fit["A"].get<double>() * std::exp(fit["B"].get<double>() * x[i] * x[i]), mean[i], 1e-4 * mean[i]);
  EXPECT_TRUE(j["shapes"][0]["power_divergence"].is_null());
  const std::string svg = read_text(dir / "clogging.svg");
  EXPECT_NE(svg.find("id=\"series-circle\""), std::string::npos);
  EXPECT_NE(svg.find("id=\"series-circle-exponential\""), std::string::npos);
  EXPECT_NE(read_text(dir / "summary.md").find("| circle |"), std::string::npos);
}

// The quick profiles study: discs at 5 and 7 d_eq in the refilled flat silo. Each case's
// fit is reported, and its collapsed profile is the self-similar form: v/v0 within 15 % of
// 1 at the centre (|2x/D| < 0.25) and below 0.8 in the outer bins (|2x/D| > 0.75), where
// (1 - u^2)^(1/2) < 0.66, as a flat (plug) or a wrong-scaled profile would not be.
TEST(ProfilesStudy, EachCaseHasItsFitAndTheProfilesCollapse) {
  const fs::path dir = fs::path(SIPDEM_STUDY_E2E_DIR) / "profiles";
  std::vector<std::string> h;
  const auto rows = read_csv(dir / "profiles.csv", h);
  std::map<std::string, std::vector<std::pair<double, double>>> points;  // D_over_d -> (2x/D, v/v0)
  for (const auto& r : rows) {
    for (const char* c : {"v0", "v0_over_sqrt_gD", "r2", "two_x_over_D", "v_over_v0"})
      ASSERT_FALSE(r[column(h, c)].empty()) << c;
    const double v0 = std::stod(r[column(h, "v0")]), r2 = std::stod(r[column(h, "r2")]);
    const double scaled = std::stod(r[column(h, "v0_over_sqrt_gD")]), D = std::stod(r[column(h, "orifice")]);
    EXPECT_TRUE(std::isfinite(v0) && v0 > 0.0);
    EXPECT_NEAR(scaled, v0 / std::sqrt(9.81 * D), 1e-5 * scaled);
    EXPECT_GT(r2, 0.8);
    EXPECT_LE(r2, 1.0);
    points[r[column(h, "D_over_d")]].push_back({std::stod(r[column(h, "two_x_over_D")]), std::stod(r[column(h, "v_over_v0")])});
  }
  ASSERT_EQ(points.size(), 2u);
  EXPECT_TRUE(points.count("5") && points.count("7"));
  for (const auto& [width, pts] : points) {
    EXPECT_EQ(pts.size(), 12u) << width;  // outlet.bins, every bin with solid
    double centre = 0.0;
    int n = 0;
    for (const auto& [u, v] : pts) {
      EXPECT_TRUE(std::isfinite(v)) << width;
      if (std::abs(u) < 0.25) {
        centre += v;
        ++n;
      }
      if (std::abs(u) > 0.75) {
        EXPECT_LT(v, 0.8) << width << " at " << u;
      }
    }
    ASSERT_GT(n, 0);
    EXPECT_NEAR(centre / n, 1.0, 0.15) << width;
  }
  const auto j = nlohmann::json::parse(read_text(dir / "profiles.json"));
  std::vector<std::string> ch;
  const auto cases = read_csv(dir / "cases.csv", ch);  // in the order of profiles.json's cases
  ASSERT_EQ(j["cases"].size(), 2u);
  ASSERT_EQ(cases.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const auto& c = j["cases"][i];
    const auto s = nlohmann::json::parse(read_text(dir / "cases" / cases[i][0] / "summary.json"));
    EXPECT_TRUE(s["inputs"]["hopper"]["refill"].get<bool>());
    EXPECT_DOUBLE_EQ(s["inputs"]["hopper"]["base_angle"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(c["r2"].get<double>(), s["outlet"]["r2"].get<double>());
    // Refilled below its supply, the bed stays steady: it holds its whole charge at the end.
    EXPECT_GE(s["counts"]["in_bed"].get<int>(), s["counts"]["inserted"].get<int>() - 10);
  }
  const std::string svg = read_text(dir / "profiles.svg");
  EXPECT_NE(svg.find("id=\"series-self-similar\""), std::string::npos);
  EXPECT_NE(read_text(dir / "profiles_v0.svg").find("id=\"series-circle\""), std::string::npos);
  EXPECT_NE(read_text(dir / "summary.md").find("| circle | 14.384 | 5.000 | 1 |"), std::string::npos);
}

// The reduced flat-silo Beverloo study: the fit (n = 3/2) through its two widths exists, with
// C within the literature's 0.5-1.1 and k in 0-3, and every case ran in the flat silo.
TEST(BeverlooFlatStudy, FitsTheLawThroughBothWidths) {
  const fs::path dir = fs::path(SIPDEM_STUDY_E2E_DIR) / "beverloo_flat";
  const auto j = nlohmann::json::parse(read_text(dir / "beverloo.json"));
  ASSERT_EQ(j["groups"].size(), 1u);
  const auto& g = j["groups"][0];
  EXPECT_DOUBLE_EQ(g["base_angle"].get<double>(), 0.0);
  ASSERT_EQ(g["points"].size(), 2u);
  ASSERT_TRUE(g["fit"].is_object());
  const double C = g["fit"]["C"].get<double>(), k = g["fit"]["k"].get<double>(), d = g["d"].get<double>();
  EXPECT_GT(C, 0.5);
  EXPECT_LT(C, 1.1);
  EXPECT_GT(k, 0.0);
  EXPECT_LT(k, 3.0);
  for (const auto& p : g["points"]) {
    const double D = p["orifice"].get<double>(), rho_b = p["bulk_density"].get<double>();
    EXPECT_NEAR(C * rho_b * std::sqrt(9.81) * std::pow(D - k * d, 1.5), p["flow_kg_per_second_per_metre"].get<double>(),
                1e-6 * p["flow_kg_per_second_per_metre"].get<double>());
  }
  for (const char* name : {"circle_a0_D20_s1", "circle_a0_D30_s1"}) {
    const auto s = nlohmann::json::parse(read_text(dir / "cases" / name / "summary.json"));
    EXPECT_DOUBLE_EQ(s["inputs"]["hopper"]["base_angle"].get<double>(), 0.0) << name;
    EXPECT_DOUBLE_EQ(s["inputs"]["hopper"]["width"].get<double>(), 0.1) << name;
  }
}

}  // namespace
