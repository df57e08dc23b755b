// End to end: the sipdem program runs the small hopper (300 hexagons) through filling,
// settling and discharge, and the files it writes obey the invariants of the scenario.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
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

class EndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = fs::temp_directory_path() / "sipdem_e2e_small_hopper";
    fs::remove_all(out_);
    const std::string cmd = std::string(SIPDEM_BINARY) + " run " + SIPDEM_EXAMPLES_DIR + "/small_hopper.toml --out " +
                            out_.string() + " --threads 2 > " + (fs::temp_directory_path() / "sipdem_e2e.log").string() +
                            " 2>&1";
    const int status = std::system(cmd.c_str());
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  static fs::path out_;
  static int exit_code_;
};
fs::path EndToEnd::out_;
int EndToEnd::exit_code_ = -1;

TEST_F(EndToEnd, RunSucceedsAndWritesItsFiles) {
  ASSERT_EQ(exit_code_, 0);
  for (const char* f : {"summary.json", "discharge.csv", "series.csv"}) {
    EXPECT_TRUE(fs::exists(out_ / f)) << f;
    EXPECT_GT(fs::file_size(out_ / f), 0u) << f;
  }
}

TEST_F(EndToEnd, DischargedFractionIsNonDecreasingAndReachesTheBed) {
  ASSERT_EQ(exit_code_, 0);
  std::vector<std::string> h;
  const auto rows = read_csv(out_ / "discharge.csv", h);
  ASSERT_GT(rows.size(), 10u);
  const size_t t = column(h, "t"), n = column(h, "discharged"), f = column(h, "fraction");
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_GE(std::stod(rows[i][t]), std::stod(rows[i - 1][t]));
    EXPECT_GE(std::stod(rows[i][f]), std::stod(rows[i - 1][f]));
    EXPECT_EQ(std::stoi(rows[i][n]), std::stoi(rows[i - 1][n]) + 1);
  }
}

TEST_F(EndToEnd, CountIsConservedAndOverlapBoundedAtEveryRow) {
  ASSERT_EQ(exit_code_, 0);
  std::vector<std::string> h;
  const auto rows = read_csv(out_ / "series.csv", h);
  ASSERT_GT(rows.size(), 20u);
  const size_t bed = column(h, "in_bed"), dis = column(h, "discharged"), ov = column(h, "max_overlap_over_ds");
  const size_t ph = column(h, "phase");
  bool saw_fill = false, saw_discharge = false;
  for (const auto& r : rows) {
    EXPECT_EQ(std::stoi(r[bed]) + std::stoi(r[dis]), 300) << "in bed + discharged = inserted";
    EXPECT_LT(std::stod(r[ov]), overlap_bound);
    saw_fill |= r[ph] == "fill";
    saw_discharge |= r[ph] == "discharge";
  }
  EXPECT_TRUE(saw_fill);
  EXPECT_TRUE(saw_discharge);
}

TEST_F(EndToEnd, SummaryReportsAPositiveFlowRateAndConsistentCounts) {
  ASSERT_EQ(exit_code_, 0);
  std::ifstream in(out_ / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["model"], "rigid");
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

}  // namespace
