#pragma once
// The result files of a run: streamed CSV (series.csv, discharge.csv) and summary.json.
// Every write is checked; a failure throws OutputError naming the path.
#include <cstdio>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace sipdem {

struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A CSV file written row by row and flushed at each row, so a run that dies leaves a
// readable file.
class CsvFile {
 public:
  CsvFile(std::string path, const std::string& header);
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  void row(const std::string& line);
  void close();

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

// Writes text to path through a temporary file and a rename: readers never see half a file.
void write_file_atomically(const std::string& path, const std::string& text);

// Creates the output directory (and parents).
void make_output_dir(const std::string& dir);

}  // namespace sipdem
