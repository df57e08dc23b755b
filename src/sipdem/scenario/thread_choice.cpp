#include "sipdem/scenario/thread_choice.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

namespace sipdem {

namespace {

// Steps a held choice runs between its checks for a change of phase or of the host count.
constexpr int64_t held_chunk_steps = 1000;

// The thread count of trial slice k: one, all cores, all cores, one.
int slice_threads(const ThreadChoice& ch, int k) { return k == 0 || k == 3 ? 1 : ch.cores; }

bool retime_due(const ThreadChoice& ch, const RunState& st) {
  return st.result.steps - ch.chosen_at_step >= ThreadChoice::hold_steps || st.phase != ch.chosen_in_phase ||
         2 * st.world.hosts.size() < ch.chosen_at_hosts;
}

}  // namespace

ThreadChoice thread_choice(int requested, int cores) {
  ThreadChoice ch;
  ch.cores = std::max(1, cores);
  ch.automatic = requested <= 0 && ch.cores > 1;
  ch.threads = requested > 0 ? requested : 1;
  ch.trial_slice = ch.automatic ? 0 : ThreadChoice::trial_slices;
  return ch;
}

std::string describe(const ThreadChoice& ch) {
  return ch.automatic ? fmt::format("auto (1 or {}, chosen by timing)", ch.cores) : fmt::format("{}", ch.threads);
}

bool record_trial_slice(ThreadChoice& ch, double wall, int64_t steps) {
  const int k = ch.trial_slice;
  const size_t on = slice_threads(ch, k) == 1 ? 0 : 1;
  const double per_step = wall / static_cast<double>(std::max<int64_t>(steps, 1));
  // slices 0 and 1 open the trial for their counts, 2 and 3 close it
  ch.least_wall_per_step[on] = k < 2 ? per_step : std::min(ch.least_wall_per_step[on], per_step);
  ch.trial_slice = k + 1;
  if (k == 0) return false;
  const double ratio = ch.least_wall_per_step[0] / ch.least_wall_per_step[1];  // one thread over all cores
  const bool clear = k == 1 && (ratio > ThreadChoice::clear_ratio || ratio < 1.0 / ThreadChoice::clear_ratio);
  if (ch.trial_slice < ThreadChoice::trial_slices && !clear) return false;
  ch.trial_slice = ThreadChoice::trial_slices;
  ch.threads = ratio > 1.0 ? ch.cores : 1;
  return true;
}

void advance_run_on_threads(RunState& st, const ResolvedCase& c, const RunCallbacks& cb, int64_t max_steps,
                            ThreadChoice& ch) {
  if (!ch.automatic) {
    omp_set_num_threads(ch.threads);
    advance_run(st, c, cb, max_steps);
    return;
  }
  double& slice_wall = ch.slice_wall;
  int64_t& slice_steps = ch.slice_steps;
  int64_t left = max_steps;  // negative: to the end
  while (!st.done && left != 0) {
    if (ch.trial_slice == ThreadChoice::trial_slices && retime_due(ch, st))
      ch.trial_slice = 0, slice_wall = 0.0, slice_steps = 0;
    const bool timing = ch.trial_slice < ThreadChoice::trial_slices;
    const int threads = timing ? slice_threads(ch, ch.trial_slice) : ch.threads;
    int64_t n = timing ? ThreadChoice::trial_steps - slice_steps : held_chunk_steps;
    if (left > 0) n = std::min(n, left);
    omp_set_num_threads(threads);
    const int64_t steps_before = st.result.steps;
    const auto t0 = std::chrono::steady_clock::now();
    advance_run(st, c, cb, n);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int64_t ran = st.result.steps - steps_before;
    (threads == 1 ? ch.steps_on_one : ch.steps_on_cores) += ran;
    if (left > 0) left -= ran;
    if (!timing) continue;
    slice_wall += wall;
    slice_steps += ran;
    if (slice_steps < ThreadChoice::trial_steps && !st.done) continue;
    const int before = ch.threads;
    const bool chosen = record_trial_slice(ch, slice_wall, slice_steps);
    slice_wall = 0.0, slice_steps = 0;
    if (!chosen) continue;
    ch.chosen_at_step = st.result.steps;
    ch.chosen_at_hosts = st.world.hosts.size();
    ch.chosen_in_phase = st.phase;
    const bool tell = !ch.told || ch.threads != before;
    ch.told = true;
    if (cb.note && tell)
      cb.note(fmt::format("threads: {} at t = {:.3f} s ({}, {} particles): 1 thread takes {:.2f}x the wall time per "
                          "step of {} (slices of {} steps)",
                          ch.threads, st.world.time, to_string(st.phase), st.world.hosts.size(),
                          ch.least_wall_per_step[0] / ch.least_wall_per_step[1], ch.cores, ThreadChoice::trial_steps));
  }
}

}  // namespace sipdem
