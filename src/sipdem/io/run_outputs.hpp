#pragma once
// The result files of one hopper run in its output directory, as `sipdem run` writes
// them: series.csv and discharge.csv row by row, the frames every output.frame_interval,
// and summary.json at the end. Shared by the command line and the Python module.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sipdem/io/checkpoint.hpp"
#include "sipdem/io/frame_output.hpp"
#include "sipdem/io/output_files.hpp"
#include "sipdem/io/summary.hpp"

namespace sipdem {

class RunOutputs {
 public:
  // Creates dir and the CSV files; with `resumed` (the checkpoint's marks), reopens them
  // cut back to the recorded lengths instead. Throws OutputError.
  RunOutputs(const std::string& dir, const ResolvedCase& r, const std::vector<OutputMark>* resumed = nullptr);
  // Adds the writers of the rows and frames to cb (its other callbacks stay).
  void attach(RunCallbacks& cb);
  // Forces the CSV files to the disk and returns their lengths, for a checkpoint.
  std::vector<OutputMark> sync();
  // Closes the CSV files, writes the mean fields (if frames were written; returns how
  // many frames were averaged) and summary.json; returns the summary.
  nlohmann::json finish(const ResolvedCase& r, const RunResult& res, const RunInfo& info, int& averaged);

 private:
  std::string dir_;
  double frame_interval_;
  CsvFile series_, discharge_;
  FrameOutput frames_;
};

// The row of series.csv and of discharge.csv (without the newline).
std::string series_csv_row(const SeriesRow& s);
std::string discharge_csv_row(const ExitEvent& e);

}  // namespace sipdem
