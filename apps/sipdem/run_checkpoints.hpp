#pragma once
// `run` with checkpoints: the hopper advances in chunks of steps; between chunks the
// loop writes a checkpoint when one is due (simulated or wall-clock interval) and stops
// with a final checkpoint when SIGINT or SIGTERM arrived.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sipdem/io/checkpoint.hpp"
#include "sipdem/scenario/thread_choice.hpp"

namespace sipdem::cli {

// Steps between two looks at the stop flag and the checkpoint schedule: a few
// milliseconds to a second of wall time, so a signal is answered promptly.
inline constexpr int64_t steps_per_chunk = 1000;

struct CheckpointPlan {
  std::string dir;
  double sim_interval = 0.0;   // s of simulated time, 0 = none
  double wall_interval = 0.0;  // s of wall time, 0 = none
  uint64_t fingerprint = 0;
  // Forces the output files to the disk and returns their lengths.
  std::function<std::vector<OutputMark>()> outputs;
};

struct DriveEnd {
  int signal = 0;                // the stop signal, 0 if the run finished
  std::string last_checkpoint;   // path of the newest checkpoint written ("" if none)
};

// Advances `st` to its end or to a stop signal, on the threads `threads` chooses. Throws
// NumericalFailure (the last good checkpoint stays) and OutputError.
DriveEnd drive_hopper(RunState& st, const ResolvedCase& c, const RunCallbacks& cb, const CheckpointPlan& plan,
                      ThreadChoice& threads);

}  // namespace sipdem::cli
