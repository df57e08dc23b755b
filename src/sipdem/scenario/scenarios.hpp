#pragma once
// The scenarios a case can select, by the case and by the name a checkpoint records.
#include <string_view>

#include "sipdem/scenario/run.hpp"

namespace sipdem {

// The scenario of a case: today every case is a hopper (scenario/hopper_run.hpp).
const Scenario& case_scenario(const ResolvedCase& c);

// The scenario of this name, nullptr if there is none.
const Scenario* find_scenario(std::string_view name);

}  // namespace sipdem
