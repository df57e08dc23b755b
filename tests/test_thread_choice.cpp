// simulation.threads = 0 (scenario/thread_choice.hpp): the choice between one thread and all
// cores follows the timings, the faster slice of each count deciding; an explicit count is
// obeyed; and a run advanced under the automatic choice, in chunks that cut its trial
// slices short, ends bit for bit where a one-thread run ends.
#include <gtest/gtest.h>
#include <omp.h>

#include <string>
#include <vector>

#include "sipdem/io/case_file.hpp"
#include "sipdem/io/checkpoint.hpp"
#include "sipdem/scenario/thread_choice.hpp"

namespace {

using namespace sipdem;

// The count a trial of slices (one thread, all cores, all cores, one thread) of equal steps
// picks from their wall times; the trial must end with the last of them.
int picked(const std::vector<double>& walls) {
  ThreadChoice ch = thread_choice(0, 2);
  for (size_t k = 0; k < walls.size(); ++k)
    EXPECT_EQ(record_trial_slice(ch, walls[k], 500), k + 1 == walls.size()) << k;
  return ch.threads;
}

TEST(ThreadChoice, AnExplicitCountIsObeyedAndOneCoreHasNothingToChoose) {
  const ThreadChoice two = thread_choice(2, 16);
  EXPECT_FALSE(two.automatic);
  EXPECT_EQ(two.threads, 2);
  EXPECT_EQ(describe(two), "2");
  const ThreadChoice one_core = thread_choice(0, 1);
  EXPECT_FALSE(one_core.automatic);
  EXPECT_EQ(one_core.threads, 1);
  const ThreadChoice automatic = thread_choice(0, 8);
  EXPECT_TRUE(automatic.automatic);
  EXPECT_EQ(describe(automatic), "auto (1 or 8, chosen by timing)");
}

TEST(ThreadChoice, TheFasterCountWins) {
  EXPECT_EQ(picked({1.0, 0.8, 0.82, 1.02}), 2);
  EXPECT_EQ(picked({1.0, 1.2, 1.25, 0.98}), 1);
}

// Two first slices more than 1.5x apart decide at once.
TEST(ThreadChoice, AClearDifferenceDecidesAfterTwoSlices) {
  EXPECT_EQ(picked({1.0, 1.6}), 1);
  EXPECT_EQ(picked({1.6, 1.0}), 2);
}

// A later slice of a count slowed by something else (a frame written, a burst of rebuilds,
// the machine) does not decide: each count is judged by its faster slice.
TEST(ThreadChoice, OneSlowSliceDoesNotDecide) {
  EXPECT_EQ(picked({1.0, 0.9, 4.0, 1.0}), 2);
  EXPECT_EQ(picked({1.0, 1.1, 1.2, 5.0}), 1);
}

TEST(ThreadChoice, TimingsArePerStep) {
  ThreadChoice ch = thread_choice(0, 2);
  record_trial_slice(ch, 1.0, 500);   // one thread
  record_trial_slice(ch, 0.7, 300);   // all cores: less wall over fewer steps, more per step
  record_trial_slice(ch, 0.7, 300);
  EXPECT_TRUE(record_trial_slice(ch, 1.0, 500));
  EXPECT_EQ(ch.threads, 1);
}

// 3000 steps of the small hopper in chunks of 130 steps under the automatic choice: the
// trial runs through the chunks (slices of 500 steps timed as one), a choice is made and
// told, every step is counted on one count or the other, and the state is the one a
// single thread reaches.
TEST(ThreadChoice, AnAutomaticRunEndsWhereOneThreadEnds) {
  const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml",
                                  {"particles.count=60", "output.frame_interval=0"});
  ASSERT_TRUE(lc.ok());
  ThreadChoice one = thread_choice(1, 2), automatic = thread_choice(0, 2);
  RunState a = start_run(lc.resolved), b = start_run(lc.resolved);
  std::vector<std::string> notes;
  RunCallbacks told;
  told.note = [&](const std::string& s) { notes.push_back(s); };
  for (int k = 0; k < 3000 / 130 + 1; ++k) {
    advance_run_on_threads(a, lc.resolved, {}, 130, one);
    advance_run_on_threads(b, lc.resolved, told, 130, automatic);
  }
  const int64_t steps = b.result.steps;
  EXPECT_EQ(steps, 130 * (3000 / 130 + 1));
  EXPECT_EQ(automatic.steps_on_one + automatic.steps_on_cores, steps);
  EXPECT_GE(automatic.chosen_at_step, 2 * ThreadChoice::trial_steps);  // a trial of 500-step slices is over
  ASSERT_FALSE(notes.empty());
  EXPECT_NE(notes.front().find("threads: "), std::string::npos) << notes.front();
  EXPECT_EQ(encode_checkpoint(0, a, {}), encode_checkpoint(0, b, {}));
  omp_set_num_threads(1);
}

}  // namespace
