#pragma once
// `sipdem bench --ratio-case CASE`: the siphpm / rigid cost over a whole run of a case
// (`--compare representation`: spheropolygon / rigid sub-spheres; `--compare threads`: all
// cores / one thread; `--against KEY=VALUE`: the case with those overrides / as given), both
// in one process with their slices of steps taken in turn, so that the drifts of a shared
// machine's speed fall on both alike (runs timed one after the other differ by more than the
// effect). Writes no files.
#include <string>
#include <vector>

namespace sipdem::cli {

// What the two runs of run_ratio_case differ in.
enum class Compared { model, representation, threads, overrides };

// Runs the case (with the --set overrides) to its end twice, in slices of `slice_steps`
// steps taken in turn: under rigid and under siphpm (Compared::model), under rigid
// sub-spheres and as spheropolygons (representation), as given on one thread and on the
// case's simulation.threads (all cores if 0; threads: the same trajectory bit for bit, which
// it checks), or as given and with the `against` overrides too (overrides). Prints the wall
// time per simulated second of the second over the first for the whole runs and for each
// phase (fill, settle, discharge). Returns an exit code.
int run_ratio_case(const std::string& path, const std::vector<std::string>& sets, int slice_steps, Compared compared,
                   const std::vector<std::string>& against = {});

// The median of a sample (of slice ratios; --ratio takes it too). Not empty.
double median(std::vector<double> v);

}  // namespace sipdem::cli
