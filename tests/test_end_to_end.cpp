// End to end: the sipdem program runs the small hopper (300 hexagons) through filling,
// settling and discharge, and the files it writes obey the invariants of the scenario.
// The runs themselves are CTest fixtures (tests/CMakeLists.txt): each runs once, into
// SIPDEM_E2E_DIR/<name>, and these tests read what it wrote.
#include <gtest/gtest.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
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
// parameter set (docs/validation.md) bounds the maximum at 0.25 d_s. The auto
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
  const bool spheropolygon = GetParam().find("spheropolygon") != std::string::npos;
  EXPECT_EQ(s["representation"], spheropolygon ? "spheropolygon" : "subspheres");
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
  EXPECT_EQ(s["inputs"]["particles"]["sides"].get<int>(), GetParam() == "cross_spheropolygon" ? 12 : 6);
}

// cross_spheropolygon: 300 concave crosses of examples/hopper_cross.toml, cut into convex pieces.
INSTANTIATE_TEST_SUITE_P(Models, EndToEnd, ::testing::Values("rigid", "siphpm", "spheropolygon", "cross_spheropolygon"));

// The small hopper's hexagons (A = 6.5 mm^2, d_s = 0.36 mm, on_border): side
// L = sqrt(2A / (3 sqrt 3)) = 1.5817 mm in ceil(L/d_s) = 5 gaps of s = L/5. The envelope
// is A + 6 L r + pi r^2 (r = d_s/2); the union of the discs is 30 scallops less.
TEST(EndToEndCover, SummaryGivesTheHexagonsEnvelope) {
  const nlohmann::json s = summary_of("rigid");
  const nlohmann::json& e = s["particles"]["envelope"];
  const double pi = 3.14159265358979323846, A = 6.5e-6, r = 1.8e-4, d = 2.0 * r;
  const double L = std::sqrt(2.0 * A / (3.0 * std::sqrt(3.0))), gap = L / 5.0, h = gap / 2.0;
  const double envelope = A + 6.0 * L * r + pi * r * r;
  const double scallop = 2.0 * (r * h - 0.5 * h * std::sqrt(r * r - h * h) - 0.5 * r * r * std::asin(h / r));
  EXPECT_NEAR(e["area"].get<double>() / envelope, 1.0, 1e-12);
  EXPECT_NEAR(e["area_over_nominal"].get<double>(), 1.2785, 5e-5);  // +27.8 %
  EXPECT_NEAR(e["equivalent_diameter"].get<double>() / std::sqrt(4.0 * envelope / pi), 1.0, 1e-12);
  EXPECT_NEAR(e["union_area"].get<double>() / (envelope - 30.0 * scallop), 1.0, 1e-12);
  EXPECT_EQ(e["subspheres_per_side"].get<int>(), 6);
  EXPECT_NEAR(e["spacing_over_ds"].get<double>(), gap / d, 1e-12);
  EXPECT_NEAR(e["groove_angle_deg"].get<double>(), std::asin(gap / (2.0 * d)) * 180.0 / pi, 1e-9);
  EXPECT_EQ(s["inputs"]["subspheres"]["circle"], "disc");
  // The same bed on the two bases: 1 - voidage scales by A_env / A.
  const double ratio = e["area_over_nominal"].get<double>();
  EXPECT_NEAR(1.0 - s["envelope_voidage_at_opening"].get<double>(),
              (1.0 - s["voidage_at_opening"].get<double>()) * ratio, 1e-12);
}

// series.csv keeps its columns and appends the envelope basis: the global voidage is the
// same bed with A_env per particle; the orifice box's envelope solid is the larger.
TEST(EndToEndCover, SeriesGivesBothVoidageBases) {
  std::vector<std::string> h;
  const auto rows = read_csv(run_dir("rigid") / "series.csv", h);
  ASSERT_GE(h.size(), 14u);
  EXPECT_EQ(h[11], "orifice_voidage");
  EXPECT_EQ(h[12], "envelope_voidage");
  EXPECT_EQ(h[13], "envelope_orifice_voidage");
  const double ratio = summary_of("rigid")["particles"]["envelope"]["area_over_nominal"].get<double>();
  int filled_boxes = 0;
  for (const auto& r : rows) {
    const double v = std::stod(r[6]), ve = std::stod(r[12]), vo = std::stod(r[11]), voe = std::stod(r[13]);
    if (v < 1.0) {
      EXPECT_NEAR(1.0 - ve, (1.0 - v) * ratio, 2e-6) << r[0];  // six decimals written
    }
    if (vo < 1.0) {
      EXPECT_LT(voe, vo) << r[0];
      ++filled_boxes;
    }
  }
  EXPECT_GT(filled_boxes, 10);
}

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

// The small hopper's flow rate against its spread over seeds, measured once per model with
//   scripts/flow_rate_band.py build/sipdem examples/small_hopper.toml 12 [--set KEY=VALUE]
// (seeds 1-12, one thread): mean and standard deviation in particles/s.
struct FlowRateBand {
  const char* run;
  double mean, sd;
};
constexpr FlowRateBand flow_rate_bands[] = {
    {"rigid", 953.7, 107.1}, {"siphpm", 915.4, 76.4}, {"spheropolygon", 1282.0, 89.3}};

// One seed of each model (seed 1; seed 2 for the spheropolygon, tests/CMakeLists.txt).
TEST(EndToEndFlowRate, OneSeedLiesWithinThreeStandardDeviationsOfTheSeedMean) {
  for (const FlowRateBand& b : flow_rate_bands) {
    const double w = summary_of(b.run)["flow_rate_particles_per_second"].get<double>();
    EXPECT_NEAR(w, b.mean, 3.0 * b.sd) << b.run;
  }
}

// The mean of seeds 1-5 has the standard error sd / sqrt 5: a band of +-15 % for rigid.
TEST(EndToEndFlowRate, MeanOfFiveSeedsLiesWithinThreeStandardErrors) {
  double mean = 0.0;
  for (int seed = 1; seed <= 5; ++seed)
    mean += summary_of(seed == 1 ? "rigid" : "rigid_seed" + std::to_string(seed))["flow_rate_particles_per_second"]
                .get<double>() / 5.0;
  EXPECT_NEAR(mean, flow_rate_bands[0].mean, 3.0 * flow_rate_bands[0].sd / std::sqrt(5.0));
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

// simulation.threads = 0 chooses the count by timing as the run goes; the result is the
// one-thread run's, and the summary counts every step on one count or the other.
TEST(DeterminismAutoThreads, ChosenThreadsGiveTheResultOfOne) {
  const nlohmann::json one = summary_of("rigid"), chosen = summary_of("rigid_auto_threads");
  EXPECT_EQ(one["fingerprint"], chosen["fingerprint"]);
  EXPECT_EQ(one["steps"], chosen["steps"]);
  for (const char* f : {"discharge.csv", "series.csv"})
    EXPECT_EQ(file_text(run_dir("rigid") / f), file_text(run_dir("rigid_auto_threads") / f)) << f;
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one core: nothing to choose";
  const nlohmann::json& by_count = chosen["performance"]["steps_by_thread_count"];
  ASSERT_TRUE(by_count.is_object()) << chosen["performance"].dump();
  int64_t steps = 0;
  for (const auto& [count, n] : by_count.items()) steps += n.get<int64_t>();
  EXPECT_EQ(steps, chosen["steps"].get<int64_t>());
}

// The small hopper in the default configuration keeps its results bit for bit (every
// exit time and the final state, measure/fingerprint.hpp). Only a deliberate change of
// the physics or the pour may change this value; its source is `sipdem run
// examples/small_hopper.toml --threads 1 --set output.frame_interval=0`.
TEST(EndToEndFingerprint, DefaultCaseKeepsItsResults) {
  EXPECT_EQ(summary_of("rigid_no_frames")["fingerprint"], "b82386e0af866cd6");
}

}  // namespace
