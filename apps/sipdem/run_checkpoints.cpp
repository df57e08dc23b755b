#include "run_checkpoints.hpp"

#include <chrono>
#include <cmath>

#include "sipdem/io/checkpoint_files.hpp"
#include "sipdem/io/output_files.hpp"
#include "stop_signals.hpp"

namespace sipdem::cli {

namespace {

// The first multiple of `interval` after t: the schedule depends on simulated time only,
// so a resumed run checkpoints where the uninterrupted one would have.
double next_multiple(double t, double interval) { return (std::floor(t / interval + 1e-9) + 1.0) * interval; }

}  // namespace

DriveEnd drive_hopper(RunState& st, const ResolvedCase& c, const RunCallbacks& cb, const CheckpointPlan& plan,
                      ThreadChoice& threads) {
  using clock = std::chrono::steady_clock;
  DriveEnd end;
  auto save = [&] {
    const std::vector<OutputMark> marks = plan.outputs();
    end.last_checkpoint = save_checkpoint(plan.dir, st.result.steps, encode_checkpoint(plan.fingerprint, st, marks));
  };
  double next_sim = plan.sim_interval > 0.0 ? next_multiple(st.world.time, plan.sim_interval) : INFINITY;
  auto last_wall = clock::now();
  while (!st.done) {
    advance_run_on_threads(st, c, cb, steps_per_chunk, threads);
    if (st.done) break;
    if (const int sig = stop_signal()) {
      save();
      end.signal = sig;
      return end;
    }
    const bool wall_due = plan.wall_interval > 0.0 &&
                          std::chrono::duration<double>(clock::now() - last_wall).count() >= plan.wall_interval;
    if (st.world.time >= next_sim || wall_due) {
      save();
      last_wall = clock::now();
      if (plan.sim_interval > 0.0) next_sim = next_multiple(st.world.time, plan.sim_interval);
    }
  }
  return end;
}

}  // namespace sipdem::cli
