// End to end: the sipdem program runs the small hopper (300 hexagons) through filling,
// settling and discharge, and the files it writes obey the invariants of the scenario.
// The runs themselves are CTest fixtures (tests/CMakeLists.txt): each runs once, into
// SIPDEM_E2E_DIR/<name>, and these tests read what it wrote.
#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

std::vector<std::vector<std::string>> read_csv(const fs::path& p, std::vector<std::string>& header) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::vector<std::string>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  if (std::getline(in, line)) header = split(line);
  while (std::getline(in, line)) rows.push_back(split(line));
  return rows;
}

size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// Largest overlap tolerated anywhere in the run, as a fraction of d_s: the reference
// parameter set (PHYSICS.md sec. 3, item 7) bounds the maximum at 0.25 d_s. The auto
// stiffness aims at about 1 % under the bed weight and 5 % for an impact at sqrt(g d_eq);
// force chains and the impacts of the discharge reach several times those.
constexpr double overlap_bound = 0.25;


fs::path run_dir(const std::string& name) { return fs::path(SIPDEM_E2E_DIR) / name; }

nlohmann::json summary_of(const std::string& name) {
  std::ifstream in(run_dir(name) / "summary.json");
  return nlohmann::json::parse(in);
}

// The invariants every run must obey, for each model.
class EndToEnd : public ::testing::TestWithParam<std::string> {};

TEST_P(EndToEnd, WritesItsFiles) {
  for (const char* f : {"summary.json", "discharge.csv", "series.csv"}) {
    EXPECT_TRUE(fs::exists(run_dir(GetParam()) / f)) << f;
    EXPECT_GT(fs::file_size(run_dir(GetParam()) / f), 0u) << f;
  }
}

TEST_P(EndToEnd, DischargedFractionIsNonDecreasing) {
  std::vector<std::string> h;
  const auto rows = read_csv(run_dir(GetParam()) / "discharge.csv", h);
  ASSERT_GT(rows.size(), 10u);
  const size_t t = column(h, "t"), n = column(h, "discharged"), f = column(h, "fraction");
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_GE(std::stod(rows[i][t]), std::stod(rows[i - 1][t]));
    EXPECT_GE(std::stod(rows[i][f]), std::stod(rows[i - 1][f]));
    EXPECT_EQ(std::stoi(rows[i][n]), std::stoi(rows[i - 1][n]) + 1);
  }
  EXPECT_DOUBLE_EQ(std::stod(rows.back()[f]), 1.0);
}

TEST_P(EndToEnd, CountIsConservedAndOverlapBoundedAtEveryRow) {
  std::vector<std::string> h;
  const auto rows = read_csv(run_dir(GetParam()) / "series.csv", h);
  ASSERT_GT(rows.size(), 20u);
  const size_t bed = column(h, "in_bed"), dis = column(h, "discharged"), ov = column(h, "max_overlap_over_ds");
  const size_t ph = column(h, "phase");
  bool saw_fill = false, saw_settle = false, saw_discharge = false;
  for (const auto& r : rows) {
    EXPECT_EQ(std::stoi(r[bed]) + std::stoi(r[dis]), 300) << "in bed + discharged = inserted";
    EXPECT_LT(std::stod(r[ov]), overlap_bound);
    saw_fill |= r[ph] == "fill";
    saw_settle |= r[ph] == "settle";
    saw_discharge |= r[ph] == "discharge";
  }
  EXPECT_TRUE(saw_fill && saw_settle && saw_discharge);
}

TEST_P(EndToEnd, SummaryReportsAPositiveFlowRateAndConsistentCounts) {
  const nlohmann::json s = summary_of(GetParam());
  EXPECT_EQ(s["model"], GetParam() == "siphpm" ? "siphpm" : "rigid");
  EXPECT_EQ(s["representation"], GetParam() == "spheropolygon" ? "spheropolygon" : "subspheres");
  EXPECT_GT(s["dt"].get<double>(), 0.0);
  EXPECT_FALSE(s["dt_reason"].get<std::string>().empty());
  EXPECT_GT(s["steps"].get<int64_t>(), 0);
  EXPECT_GT(s["wall_seconds"].get<double>(), 0.0);
  EXPECT_GT(s["performance"]["subsphere_steps_per_second"].get<double>(), 0.0);
  ASSERT_TRUE(s["flow_rate_particles_per_second"].is_number());
  EXPECT_GT(s["flow_rate_particles_per_second"].get<double>(), 0.0);
  EXPECT_GT(s["flow_rate_kg_per_second_per_metre"].get<double>(), 0.0);
  EXPECT_EQ(s["counts"]["inserted"].get<int>(), 300);
  EXPECT_EQ(s["counts"]["discharged"].get<int>() + s["counts"]["in_bed"].get<int>(), 300);
  EXPECT_FALSE(s["clogged"].get<bool>());
  EXPECT_EQ(s["stop_reason"], "empty");
  EXPECT_LT(s["max_overlap_over_ds"].get<double>(), overlap_bound);
  EXPECT_EQ(s["inputs"]["particles"]["sides"].get<int>(), 6);
}

INSTANTIATE_TEST_SUITE_P(Models, EndToEnd, ::testing::Values("rigid", "siphpm", "spheropolygon"));

// Pseudo-rigidity with the auto restoring parameters: in the settled bed (the settle
// phase before opening) no sub-sphere stands off its anchor by more than 2 % of d_s.
TEST(EndToEndSiphpm, SettledBedIsPseudoRigid) {
  std::vector<std::string> h;
  const auto rows = read_csv(run_dir("siphpm") / "series.csv", h);
  const size_t ph = column(h, "phase"), dz = column(h, "max_dzeta_over_ds");
  int settle_rows = 0;
  for (const auto& r : rows) {
    if (r[ph] != "settle") continue;
    ++settle_rows;
    EXPECT_LT(std::stod(r[dz]), 0.02);
  }
  EXPECT_GT(settle_rows, 3);
  const nlohmann::json s = summary_of("siphpm");
  EXPECT_EQ(s["restoring"]["integrator"], "exact");
  EXPECT_GT(s["restoring"]["stiffness"].get<double>(), 0.0);
}

// With a stiff restoring spring (k_r = 100 k_c) siphpm is nearly a rigid clump: the flow
// rate of the small hopper agrees with the rigid one within 15 %.
TEST(EndToEndSiphpm, StiffSkinFlowRateMatchesRigid) {
  // Means over seeds 1-5: the flow rate of one 300-grain realisation scatters by about
  // 8 % (seed to seed, either model), so a single pair of runs cannot resolve 15 %.
  double rigid = 0.0, stiff = 0.0;
  for (int seed = 1; seed <= 5; ++seed) {
    const std::string tag = seed == 1 ? "" : "_seed" + std::to_string(seed);
    const double r = summary_of("rigid" + tag)["flow_rate_particles_per_second"].get<double>();
    const double k = summary_of("siphpm_stiff" + tag)["flow_rate_particles_per_second"].get<double>();
    std::printf("  seed %d: flow rate rigid %.1f /s, siphpm (k_r = 100 k_c) %.1f /s\n", seed, r, k);
    rigid += r / 5.0;
    stiff += k / 5.0;
  }
  std::printf("  mean over 5 seeds: rigid %.1f /s, siphpm %.1f /s, ratio %.3f\n", rigid, stiff, stiff / rigid);
  EXPECT_NEAR(stiff / rigid, 1.0, 0.15);
}

// Same seed, same result, bitwise, for any thread count: the runs on two threads give
// the same fingerprint (every exit time and the final state, bit for bit) and the same
// files as those on one.
class Determinism : public ::testing::TestWithParam<std::string> {};

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST_P(Determinism, TwoThreadsGiveTheResultOfOne) {
  const std::string one = GetParam(), two = GetParam() + "_2threads";
  EXPECT_EQ(summary_of(one)["performance"]["threads"], 1);
  EXPECT_EQ(summary_of(two)["performance"]["threads"], 2);
  EXPECT_EQ(summary_of(one)["fingerprint"], summary_of(two)["fingerprint"]);
  EXPECT_EQ(summary_of(one)["steps"], summary_of(two)["steps"]);
  for (const char* f : {"discharge.csv", "series.csv"})
    EXPECT_EQ(file_text(run_dir(one) / f), file_text(run_dir(two) / f)) << f;
}

INSTANTIATE_TEST_SUITE_P(Models, Determinism, ::testing::Values("rigid", "siphpm", "spheropolygon"));

}  // namespace
