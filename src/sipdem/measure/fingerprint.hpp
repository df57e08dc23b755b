#pragma once
// A 64-bit fingerprint (FNV-1a over the raw bits) of a run's outcome: every exit time and
// the final host and sub-sphere state. Two runs with the same fingerprint agree bit for
// bit, which is how determinism across thread counts is checked.
#include <cstdint>
#include <vector>

#include "sipdem/world/world.hpp"

namespace sipdem {

uint64_t run_fingerprint(const World& w, const std::vector<double>& exit_times);

}  // namespace sipdem
