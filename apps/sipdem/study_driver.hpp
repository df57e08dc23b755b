#pragma once
// Runs a study: writes DIR/study.toml, runs every unfinished case as `sipdem run` into
// DIR/cases/<name>/ (N at a time, spread over MPI ranks when started by mpirun), then on
// rank 0 aggregates (summary.csv, summary.md, beverloo.json, cases.csv; the clogging and
// profiles studies their own tables and plots) and calls the plot and report script
// (scripts/study_plots.py) for the others.
#include <string>

#include "sipdem/study/study_plan.hpp"

namespace sipdem::cli {

struct StudyRunOptions {
  std::string out_dir;
  int jobs = 0;       // cases at once per rank; 0 = all cores, or 1 per rank under mpirun
  bool plots = true;  // run the plot and report script
};

// Returns the exit code: 0 ok, 1 a case or the plots failed, 2 bad settings.
int run_study(const study::StudySettings& s, const StudyRunOptions& o);

}  // namespace sipdem::cli
