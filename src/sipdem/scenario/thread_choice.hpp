#pragma once
// The OpenMP thread count of a run. An explicit count is obeyed. simulation.threads = 0
// ("auto") chooses between one thread and all cores by timing: a run gives the same result
// bit for bit on any thread count, so the choice changes its speed only, and which is faster
// depends on the run's size, its phase and the machine (docs/benchmarks.md, "Threads").
//
// A choice times slices of trial_steps steps on one thread and on all cores and keeps the
// count with the less wall time per step. If the first two differ by more than clear_ratio
// that decides; else two more follow, all cores then one thread (so a drift of the machine's
// speed falls on both alike), and each count is judged by its faster slice (a frame or a
// burst of rebuilds in one slice does not decide). It times again after hold_steps steps,
// at a change of phase, and when half the particles have left since the last choice.
#include <cstdint>
#include <string>

#include "sipdem/scenario/run.hpp"

namespace sipdem {

struct ThreadChoice {
  static constexpr int64_t trial_steps = 500;
  static constexpr int trial_slices = 4;
  static constexpr int64_t hold_steps = 50000;
  static constexpr double clear_ratio = 1.5;

  bool automatic = false;  // simulation.threads = 0 on a machine of several cores
  int cores = 1;           // the other candidate besides one thread
  int threads = 1;         // the count in use
  // While timing: the slice (0-3) due next; trial_slices when holding a choice.
  int trial_slice = trial_slices;
  double least_wall_per_step[2] = {0.0, 0.0};  // this trial's, one thread and all cores, s
  // The slice being timed so far (a slice cut short by a caller's step count goes on at
  // the next call and is timed as one).
  double slice_wall = 0.0;  // s
  int64_t slice_steps = 0;
  // When the choice was made: its step, host count and phase.
  int64_t chosen_at_step = 0;
  size_t chosen_at_hosts = 0;
  Phase chosen_in_phase = Phase::fill;
  bool told = false;  // the first choice has been told (later ones only when they change)
  // Steps run on each count so far (automatic) by this process: a resumed run counts from
  // its resumption, and its first choice is timed afresh.
  int64_t steps_on_one = 0, steps_on_cores = 0;
};

// The choice for a requested count (0: automatic) on a machine of `cores` cores (one core:
// one thread, nothing to choose).
ThreadChoice thread_choice(int requested, int cores);

// The thread count as the run's first lines give it: "2" or "auto (1 or 2, chosen by timing)".
std::string describe(const ThreadChoice& choice);

// advance_run for up to max_steps steps (all to the end if negative) on the chosen thread
// count, timing slices as the choice needs; a new choice is told through cb.note.
void advance_run_on_threads(RunState& st, const ResolvedCase& c, const RunCallbacks& cb, int64_t max_steps,
                            ThreadChoice& choice);

// The part of an automatic choice that decides from timings: records that the trial's slice
// due (choice.trial_slice) took `wall` s for `steps` steps; returns whether the trial is
// complete, when choice.threads holds the faster count.
bool record_trial_slice(ThreadChoice& choice, double wall, int64_t steps);

}  // namespace sipdem
