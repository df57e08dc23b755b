// The clogging protocol: avalanche statistics against hand-computed values, a silo of
// discs through an orifice of 3 d_eq that clogs, is unclogged by each perturbation and
// flows again, and a checkpoint taken during a perturbation that continues bit for bit.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <string>
#include <vector>

#include "sipdem/io/case_file.hpp"
#include "sipdem/io/checkpoint.hpp"
#include "sipdem/scenario/avalanche_stats.hpp"
#include "sipdem/scenario/clogging.hpp"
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

TEST(AvalancheStats, TooFewForTheFitAndTheError) {
  const AvalancheStats st = avalanche_stats({{0.0, 1.0, 5, 0.2}});
  EXPECT_EQ(st.count, 1);
  EXPECT_FALSE(st.size_standard_error);
  EXPECT_FALSE(st.fit);
  EXPECT_FALSE(avalanche_stats({}).clogging_probability);
}

// 150 discs refilled in a flat-bottomed silo above an orifice of 3 d_eq (the silo of
// examples/silo_clogging.toml), clogs detected after 0.2 s.
ResolvedCase narrow_silo(std::vector<std::string> sets) {
  for (const char* s : {"particles.shape=\"circle\"", "particles.count=150", "hopper.width=0.05", "hopper.height=0.25",
                        "hopper.base_angle=0", "hopper.orifice=0.00863", "hopper.refill=true",
                        "clogging.detect_time=0.2", "simulation.end_time=3", "output.frame_interval=0"})
    sets.push_back(s);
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
