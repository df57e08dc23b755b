// End to end: the quick roundness study (reduced to one seed and 150 particles to fit
// CI), and the same reduced study with --jobs 1 and with 2 MPI ranks. The studies are
// CTest fixtures (tests/CMakeLists.txt); these tests read what they wrote.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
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

}  // namespace
