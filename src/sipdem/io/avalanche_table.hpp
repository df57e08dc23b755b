#pragma once
// avalanches.csv of a clogging run: one row per avalanche ended by a clog.
#include <string>
#include <vector>

#include "sipdem/scenario/run.hpp"

namespace sipdem {

inline constexpr const char* avalanches_header = "index,start,end,size,duration,clog_duration";

// The whole file, header included; times in s since opening.
std::string avalanches_csv(const std::vector<Avalanche>& avalanches);

}  // namespace sipdem
