#include "sipdem/scenario/scenarios.hpp"

#include <array>

#include "sipdem/scenario/hopper_run.hpp"

namespace sipdem {

namespace {

constexpr std::array<const Scenario*, 1> all_scenarios{&hopper_scenario};

}  // namespace

const Scenario& case_scenario(const ResolvedCase&) { return hopper_scenario; }

const Scenario* find_scenario(std::string_view name) {
  for (const Scenario* s : all_scenarios)
    if (name == s->name) return s;
  return nullptr;
}

}  // namespace sipdem
