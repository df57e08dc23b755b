#pragma once
// Console progress of a run: phase, simulated time, discharged fraction, steps per
// second and an ETA. On a terminal one line is redrawn in place; otherwise (CI logs,
// files) a plain line is printed every few seconds.
#include <chrono>
#include <cstdio>

#include "sipdem/scenario/run.hpp"

namespace sipdem {

class ProgressPrinter {
 public:
  explicit ProgressPrinter(std::FILE* out, double end_time);
  void update(const Progress& p);
  void finish();  // ends the redrawn line

 private:
  std::FILE* out_;
  bool tty_;
  double end_time_;
  std::chrono::steady_clock::time_point start_, last_print_;
  int64_t last_steps_ = 0;
  double last_t_ = 0.0;
  double wall_per_sim_ = 0.0;  // wall seconds per simulated second, smoothed
  bool drawn_ = false;
};

}  // namespace sipdem
