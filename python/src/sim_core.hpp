#pragma once
// What stands behind sipdem.Simulation: one hopper run advanced on request, with the
// result files of `sipdem run` (when it has an output directory) and its series rows and
// exits kept in memory. Plain C++: the Python binding (module.cpp) adds the GIL, the
// NumPy views and the callbacks.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sipdem/io/case_file.hpp"
#include "sipdem/io/run_outputs.hpp"
#include "sipdem/scenario/run.hpp"
#include "sipdem/scenario/thread_choice.hpp"

namespace sipdem::python {

class SimCore {
 public:
  // A fresh run of c; with `dir`, the result files go there (an existing run's files
  // there are refused unless `force`, which removes them). threads <= 0: as the case
  // says (thread_choice.hpp; 0 there: one thread or all cores, chosen by timing). Throws OutputError.
  SimCore(const ResolvedCase& c, const std::string& dir, bool force, int threads);
  // The run whose newest valid checkpoint is in dir, continued with its files there.
  // Throws OutputError (no usable checkpoint, files that do not belong to it).
  static std::unique_ptr<SimCore> resume(const ResolvedCase& c, const std::string& dir, int threads);

  // At most n steps (fewer if the run ends). Throws NumericalFailure, OutputError.
  void advance(int64_t n);
  // Steps that take the clock to t (or to the end of the run): how many advance needs.
  int64_t steps_to(double t) const;

  // Writes a checkpoint into dir (the output directory when empty); returns its path.
  std::string checkpoint(const std::string& dir);
  // summary.json of the run so far (the whole run once it is done).
  nlohmann::json summary() const;
  // The picture of the world now (frame_output.hpp) as PNG bytes.
  std::string render(Colouring colour) const;

  const ResolvedCase& resolved() const { return c_; }
  RunState& state() { return st_; }
  const RunState& state() const { return st_; }
  const std::vector<SeriesRow>& series() const { return series_; }
  const std::vector<ExitEvent>& exits() const { return exits_; }
  const std::string& dir() const { return dir_; }
  int threads() const { return threads_.threads; }  // the count in use now
  uint64_t fingerprint() const { return fingerprint_; }

 private:
  SimCore(const ResolvedCase& c, const std::string& dir, int threads);
  void attach();
  void finish();

  ResolvedCase c_;
  std::string dir_;
  ThreadChoice threads_;
  uint64_t fingerprint_;
  RunState st_;
  std::unique_ptr<RunOutputs> out_;
  RunCallbacks cb_;
  std::vector<SeriesRow> series_;
  std::vector<ExitEvent> exits_;
  double wall_ = 0.0;  // s spent stepping
  bool finished_ = false;
};

}  // namespace sipdem::python
