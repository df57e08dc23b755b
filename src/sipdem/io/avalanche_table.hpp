#pragma once
// The files of a clogging run: avalanches.csv, one row per avalanche ended by a clog with
// the measures of the arch that ended it; arches/NNNN.csv, that arch's grains; and the
// plots (io/avalanche_plots.hpp).
#include <string>
#include <vector>

#include "sipdem/scenario/run.hpp"

namespace sipdem {

inline constexpr const char* avalanches_header =
    "index,start,end,size,duration,clog_duration,arch_size,arch_span,arch_height";
inline constexpr const char* arch_header = "grain,id,x,y,angle";

// The whole file, header included; times in s since opening, arch span and height in m
// (scenario/arch.hpp; empty cells for an avalanche whose clog had no spanning chain).
std::string avalanches_csv(const std::vector<Avalanche>& avalanches);

// One arch, left end first: its grains' ids (insertion indices), centroids (m) and angles (rad).
std::string arch_csv(const std::vector<ArchGrain>& arch);

// arches/NNNN.csv of avalanche k (zero-based, as avalanches.csv's index).
std::string arch_file_name(size_t k);

// Writes them all into dir (each atomically). Throws OutputError.
void write_clogging_outputs(const std::string& dir, const RunResult& res);

}  // namespace sipdem
