#pragma once
// summary.json of a run: the inputs as resolved, the time step and stiffness with their
// reasons, the counts, the flow rates and the performance figures.
#include <nlohmann/json.hpp>

#include "sipdem/scenario/hopper_case.hpp"
#include "sipdem/scenario/run.hpp"
#include "sipdem/scenario/thread_choice.hpp"

namespace sipdem {

struct RunInfo {
  double wall_seconds = 0.0;
  int threads = 1;  // the count in use at the end
  int subspheres_at_start = 0;
  // simulation.threads = 0: the steps run on one thread and on all cores (thread_choice.hpp)
  bool threads_chosen = false;
  int cores = 1;
  int64_t steps_on_one = 0, steps_on_cores = 0;
};

RunInfo run_info(double wall_seconds, const ThreadChoice& threads, int subspheres_at_start);

nlohmann::json resolved_inputs_json(const ResolvedCase& r);
nlohmann::json summary_json(const ResolvedCase& r, const RunResult& res, const RunInfo& info);

}  // namespace sipdem
