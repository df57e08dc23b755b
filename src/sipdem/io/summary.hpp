#pragma once
// summary.json of a run: the inputs as resolved, the time step and stiffness with their
// reasons, the counts, the flow rates and the performance figures.
#include <nlohmann/json.hpp>

#include "sipdem/scenario/hopper_case.hpp"
#include "sipdem/scenario/run.hpp"

namespace sipdem {

struct RunInfo {
  double wall_seconds = 0.0;
  int threads = 1;
  int subspheres_at_start = 0;
};

nlohmann::json resolved_inputs_json(const ResolvedCase& r);
nlohmann::json summary_json(const ResolvedCase& r, const RunResult& res, const RunInfo& info);

}  // namespace sipdem
