// The clogging protocol: avalanche statistics against hand-computed values and synthetic
// exponential sizes, a silo of discs through an orifice of 3 d_eq that clogs, is
// unclogged by each perturbation and flows again, the arch of each clog spanning the
// orifice and its files, the detection of a bed at rest, and a checkpoint taken during a
// perturbation that continues bit for bit.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sipdem/io/case_file.hpp"
#include "sipdem/io/checkpoint.hpp"
#include "sipdem/io/avalanche_table.hpp"
#include "sipdem/io/run_outputs.hpp"
#include "sipdem/neighbor/neighbor_list.hpp"
#include "sipdem/scenario/arch.hpp"
#include "sipdem/scenario/avalanche_stats.hpp"
#include "sipdem/scenario/clogging.hpp"
#include "sipdem/scenario/hopper_geometry.hpp"
#include "sipdem/scenario/hopper_run.hpp"
#include "sipdem/scenario/run.hpp"

namespace {

using namespace sipdem;

// Sizes 1,1,1,1,2,2,3,4: the survival function 1, 1/2, 1/4, 1/8 halves at each size, so
// the fitted line is exact with lambda = ln 2; <s> = 15/8, sd^2 = 8.875 / 7.
TEST(AvalancheStats, MeanErrorAndExactExponentialFit) {
  std::vector<Avalanche> a;
  for (int s : {1, 2, 1, 3, 1, 4, 2, 1}) a.push_back({0.0, 0.5, s, 0.2});
  const AvalancheStats st = avalanche_stats(a);
  EXPECT_EQ(st.count, 8);
  EXPECT_DOUBLE_EQ(st.mean_size, 15.0 / 8.0);
  ASSERT_TRUE(st.size_standard_error);
  EXPECT_NEAR(*st.size_standard_error, std::sqrt(8.875 / 7.0 / 8.0), 1e-12);
  ASSERT_TRUE(st.fit);
  EXPECT_NEAR(st.fit->decay_constant, std::log(2.0), 1e-12);
  EXPECT_NEAR(st.fit->r2, 1.0, 1e-12);
  EXPECT_EQ(st.fit->points, 4);
  ASSERT_TRUE(st.flow_rate);
  EXPECT_DOUBLE_EQ(*st.flow_rate, 15.0 / 4.0);  // 15 exits in 8 x 0.5 s
  EXPECT_DOUBLE_EQ(*st.clogging_probability, 8.0 / 15.0);
}

// Sizes floor(X) of an exponential X of rate lambda, at the n quantiles (k + 1/2) / n:
// P(floor X >= s) = exp(-lambda s) at every whole s, so the fit must recover lambda and
// an intercept of 0 to the sampling's resolution (2 % and 0.05 here, n = 4000).
TEST(AvalancheStats, ExponentialFitRecoversAKnownDecay) {
  const double lambda = 0.05;
  const int n = 4000;
  std::vector<Avalanche> a;
  for (int k = 0; k < n; ++k)
    a.push_back({0.0, 1.0, static_cast<int>(std::floor(-std::log((k + 0.5) / n) / lambda)), 0.2});
  const AvalancheStats st = avalanche_stats(a);
  ASSERT_TRUE(st.fit);
  EXPECT_NEAR(st.fit->decay_constant, lambda, 0.02 * lambda);
  EXPECT_NEAR(st.fit->intercept, 0.0, 0.05);
  EXPECT_GT(st.fit->r2, 0.99);
  // the mean of floor X is 1 / (e^lambda - 1)
  EXPECT_NEAR(st.mean_size, 1.0 / std::expm1(lambda), 0.01 / std::expm1(lambda));
}

TEST(AvalancheStats, TooFewForTheFitAndTheError) {
  const AvalancheStats st = avalanche_stats({{0.0, 1.0, 5, 0.2}});
  EXPECT_EQ(st.count, 1);
  EXPECT_FALSE(st.size_standard_error);
  EXPECT_FALSE(st.fit);
  EXPECT_FALSE(avalanche_stats({}).clogging_probability);
}

// 150 discs refilled in a flat-bottomed silo above an orifice of 3 d_eq (the silo of
// examples/silo_clogging.toml), clogs detected after 0.2 s.
ResolvedCase narrow_silo(const std::vector<std::string>& extra) {
  std::vector<std::string> sets;
  for (const char* s : {"particles.shape=\"circle\"", "particles.count=150", "hopper.width=0.05", "hopper.height=0.25",
                        "hopper.base_angle=0", "hopper.orifice=0.00863", "hopper.refill=true",
                        "clogging.detect_time=0.2", "simulation.end_time=3", "output.frame_interval=0"})
    sets.push_back(s);
  sets.insert(sets.end(), extra.begin(), extra.end());  // the later of two settings of a key holds
  const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml", sets);
  EXPECT_TRUE(lc.ok());
  return lc.resolved;
}

// Clogs, is unclogged, flows again: grains leave after the first clog; the rows are whole
// avalanches of positive duration and (after the first) positive size, each ended by a
// clog of at least the detect time.
void expect_unclogged(const ResolvedCase& c) {
  omp_set_num_threads(1);
  RunState st = start_run(c);
  advance_run(st, c, {});
  const RunResult& r = st.result;
  ASSERT_TRUE(r.clogged) << r.stop_reason;
  ASSERT_GE(r.avalanches.size(), 1u) << r.stop_reason;
  int exits = 0;
  for (size_t k = 0; k < r.avalanches.size(); ++k) {
    const Avalanche& a = r.avalanches[k];
    if (k > 0) {
      EXPECT_GT(a.size, 0) << "avalanche " << k << ": a perturbation that fails starts none";
    }
    EXPECT_GT(a.end - a.start, 0.0) << "avalanche " << k;
    EXPECT_GE(a.clog_duration, clog_detect_time(c.def));
    exits += a.size;
  }
  EXPECT_GT(r.discharged, r.avalanches[0].size) << "no grain left after the first clog";
  EXPECT_LE(exits, r.discharged);
}

TEST(Clogging, BlowBreaksTheClogAndTheSiloFlowsAgain) { expect_unclogged(narrow_silo({"clogging.unclog=\"blow\""})); }

TEST(Clogging, VibrationBreaksTheClogAndTheSiloFlowsAgain) {
  expect_unclogged(narrow_silo({"clogging.unclog=\"vibrate\"", "clogging.avalanches=3"}));
}

// A blow of 20 m/s^2 cannot break this silo's first arch: it is blown again and again,
// and the one clog, growing, ends the only avalanche; no empty avalanche is recorded.
TEST(Clogging, BlowThatLeavesTheArchStandingStartsNoAvalanche) {
  const ResolvedCase c = narrow_silo({"clogging.unclog=\"blow\"", "clogging.blow_acceleration=20"});
  omp_set_num_threads(1);
  const RunResult r = run_to_end(c, {});
  EXPECT_EQ(r.stop_reason, "end_time");
  ASSERT_EQ(r.avalanches.size(), 1u);
  EXPECT_GT(r.avalanches[0].size, 0);
  EXPECT_EQ(r.discharged, r.avalanches[0].size);
  const double blows = c.def.clogging.blow_duration + clog_detect_time(c.def);  // one failed try
  EXPECT_GT(r.avalanches[0].clog_duration, clog_detect_time(c.def) + 5.0 * blows);
}

TEST(Clogging, StopsAfterTheNumberOfAvalanches) {
  const ResolvedCase c = narrow_silo({"clogging.unclog=\"vibrate\"", "clogging.avalanches=2"});
  omp_set_num_threads(1);
  const RunResult r = run_to_end(c, {});
  EXPECT_EQ(r.stop_reason, "avalanches");
  EXPECT_EQ(r.avalanches.size(), 2u);
}

// The outlet profile averages only while the bed flows: its samples fit in the avalanches'
// spans (from the start of each to its last exit), so the clogs that follow them, each
// at least the detect time and all sampled by a profile taken through them, are left out.
TEST(Clogging, OutletProfileLeavesOutTheClogs) {
  const ResolvedCase c = narrow_silo({"clogging.unclog=\"blow\"", "clogging.avalanches=3"});
  omp_set_num_threads(1);
  const RunResult r = run_to_end(c, {});
  ASSERT_EQ(r.stop_reason, "avalanches");
  double flowing = 0.0, clogged = 0.0;
  for (const Avalanche& a : r.avalanches) {
    flowing += a.end - a.start;
    clogged += a.clog_duration;
  }
  const double sampled = r.outlet.samples * c.dt, n = static_cast<double>(r.avalanches.size());
  EXPECT_GT(r.outlet.samples, 0);
  EXPECT_LE(sampled, flowing + n * c.dt);
  EXPECT_GE(clogged, n * clog_detect_time(c.def));
}

// Distance from p to a wall segment.
double wall_distance(Vec2 p, const Wall& w) {
  const Vec2 d = p - closest_point_on_segment(p, w.a, w.b);
  return std::sqrt(dot(d, d));
}

// Every clog has an arch that spans the orifice: its left end within a bounding radius of
// the left bottom wall (the floor beside the orifice's left edge), its right end of the
// right one, consecutive grains within two bounding radii (touching), and no grain more
// than the arch's own height above the orifice.
void expect_arches_span(const ResolvedCase& c, const RunResult& r) {
  const std::vector<Wall> walls = HopperGeometry(c.def.hopper).walls(0.5);
  const double reach = c.decoration.max_reach;
  ASSERT_GE(r.avalanches.size(), 1u) << r.stop_reason;
  for (size_t k = 0; k < r.avalanches.size(); ++k) {
    const std::vector<ArchGrain>& arch = r.avalanches[k].arch;
    ASSERT_GE(arch.size(), 2u) << "clog " << k;
    const Vec2 first{arch.front().x, arch.front().y}, last{arch.back().x, arch.back().y};
    EXPECT_LE(wall_distance(first, walls[HopperGeometry::left_bottom_wall]), reach) << "clog " << k;
    EXPECT_LE(wall_distance(last, walls[HopperGeometry::right_bottom_wall]), reach) << "clog " << k;
    EXPECT_LT(first.x, -0.5 * c.def.hopper.orifice + reach);
    EXPECT_GT(last.x, 0.5 * c.def.hopper.orifice - reach);
    for (size_t g = 1; g < arch.size(); ++g)
      EXPECT_LE(std::hypot(arch[g].x - arch[g - 1].x, arch[g].y - arch[g - 1].y), 2.0 * reach) << "clog " << k;
    const ArchMeasures m = arch_measures(arch);
    EXPECT_EQ(m.size, static_cast<int>(arch.size()));
    EXPECT_DOUBLE_EQ(*m.span, last.x - first.x);
    EXPECT_GT(*m.span, c.def.hopper.orifice - 2.0 * reach);
    for (const ArchGrain& g : arch) EXPECT_LE(g.y, *m.height);
  }
}

TEST(Clogging, ArchOfEachClogSpansTheOrificeForSpheropolygons) {
  const ResolvedCase c = narrow_silo({"clogging.unclog=\"blow\"", "clogging.avalanches=2",
                                      "particles.representation=\"spheropolygon\""});
  omp_set_num_threads(1);
  expect_arches_span(c, run_to_end(c, {}));
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

size_t count_of(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The arches of a run of discs (their sub-sphere covers) span the orifice, and the run's
// files hold one arch file per clog, with as many grains as avalanches.csv's arch_size
// says, and the two plots with a mark per clog.
TEST(Clogging, ArchOfEachClogSpansTheOrificeAndHasItsFile) {
  const ResolvedCase c = narrow_silo({"clogging.unclog=\"blow\"", "clogging.avalanches=3"});
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "clogging_outputs";
  std::filesystem::remove_all(dir);
  omp_set_num_threads(1);
  RunOutputs out(dir.string(), c);
  RunCallbacks cb;
  out.attach(cb);
  const RunResult r = run_to_end(c, cb);
  int averaged = 0;
  out.finish(c, r, {}, averaged);
  expect_arches_span(c, r);
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "arches")) files += e.is_regular_file();
  EXPECT_EQ(files, r.avalanches.size());
  std::istringstream table(slurp(dir / "avalanches.csv"));
  std::string line;
  std::getline(table, line);
  EXPECT_EQ(line, "index,start,end,size,duration,clog_duration,arch_size,arch_span,arch_height");
  for (size_t k = 0; k < r.avalanches.size(); ++k) {
    ASSERT_TRUE(std::getline(table, line));
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 9u) << line;
    const std::string arch = slurp(dir / arch_file_name(k));
    EXPECT_EQ(std::to_string(count_of(arch, "\n") - 1), cells[6]) << arch;
    EXPECT_EQ(cells[6], std::to_string(r.avalanches[k].arch.size()));
  }
  const std::string series = slurp(dir / "avalanche_series.svg");
  EXPECT_EQ(count_of(series, "stroke-dasharray=\"4 3\" stroke-width"), r.avalanches.size());
  EXPECT_NE(series.find("id=\"series-discharged\""), std::string::npos);
  const std::string sizes = slurp(dir / "avalanche_sizes.svg");
  EXPECT_NE(sizes.find("id=\"series-survival\""), std::string::npos);
  std::filesystem::remove_all(dir);
}

// A bed at rest (the settled bed at the opening's step, rms speed below 0.01 sqrt(g d_eq),
// so KE below 5e-5 M g d_eq) is a clog for eps = 1e-4 once a fall time has passed; a flowing
// one (a wide orifice, 0.3 s after opening) is not.
TEST(Clogging, KineticEnergyDetectsABedAtRestAndNotAFlowingOne) {
  omp_set_num_threads(1);
  for (const char* orifice : {"hopper.orifice=0.00863", "hopper.orifice=0.025"}) {
    const ResolvedCase c = narrow_silo({orifice, "clogging.kinetic_energy_threshold=1e-4", "clogging.detect_time=100"});
    RunState st = start_run(c);
    while (!st.done && st.phase == Phase::fill) advance_run(st, c, {}, 100);
    while (!st.done && st.phase != Phase::discharge) advance_run(st, c, {}, 1);  // stop at the opening
    ASSERT_FALSE(st.done);
    const double fall = std::sqrt(2.0 * c.props.equivalent_diameter / c.gravity), t = st.world.time;
    EXPECT_TRUE(clog_detected(st.world, c, t - 1.01 * fall)) << "at rest at opening";
    EXPECT_FALSE(clog_detected(st.world, c, t - 0.99 * fall)) << "within a fall time";
    if (std::string(orifice) == "hopper.orifice=0.025") {
      while (st.world.time < t + 0.3) advance_run(st, c, {}, 100);
      ASSERT_FALSE(st.done) << st.result.stop_reason;
      EXPECT_FALSE(clog_detected(st.world, c, st.world.time - 1.0)) << "flowing";
    }
  }
}

// In a run the threshold detects the clogs: the detect time (50 s) is beyond end_time, so
// no clog could be found without it.
TEST(Clogging, KineticEnergyThresholdDetectsTheClogsOfARun) {
  const ResolvedCase c = narrow_silo({"clogging.unclog=\"blow\"", "clogging.avalanches=2",
                                      "clogging.kinetic_energy_threshold=1e-4", "clogging.detect_time=50"});
  omp_set_num_threads(1);
  const RunResult r = run_to_end(c, {});
  ASSERT_GE(r.avalanches.size(), 1u) << r.stop_reason;
  for (const Avalanche& a : r.avalanches)
    EXPECT_GE(a.clog_duration, std::sqrt(2.0 * c.props.equivalent_diameter / c.gravity));
  expect_arches_span(c, r);
}

// A checkpoint in the middle of a shaking continues to the same bytes as the run it came
// from, on two threads against one; the shaking starts and ends at gravity.
TEST(Clogging, CheckpointDuringThePerturbationContinuesBitForBit) {
  const ResolvedCase c = narrow_silo({"clogging.unclog=\"vibrate\""});
  omp_set_num_threads(1);
  RunState st = start_run(c);
  auto perturbing = [](const RunState& s) { return std::any_cast<const HopperScene&>(s.scene).clog.perturb_start >= 0.0; };
  while (!st.done && !perturbing(st)) advance_run(st, c, {}, 100);
  ASSERT_FALSE(st.done) << st.result.stop_reason;
  advance_run(st, c, {}, 1000);
  ASSERT_TRUE(perturbing(st));
  EXPECT_NE(st.world.gravity.y, -c.gravity);
  const uint64_t fp = case_fingerprint(c);
  Checkpoint cp = decode_checkpoint(encode_checkpoint(fp, st, {}), fp);
  advance_run(st, c, {}, 12000);
  omp_set_num_threads(2);
  advance_run(cp.state, c, {}, 12000);
  omp_set_num_threads(1);
  EXPECT_FALSE(perturbing(st));
  EXPECT_EQ(st.world.gravity.y, -c.gravity);
  EXPECT_EQ(encode_checkpoint(fp, cp.state, {}), encode_checkpoint(fp, st, {}));
}

}  // namespace
