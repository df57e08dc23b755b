#pragma once
// The result files of a run: streamed CSV (series.csv, discharge.csv) and summary.json.
// Every write is checked; a failure throws OutputError naming the path.
#include <cstdint>
#include <cstdio>
#include <optional>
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
  // With `resume_at`, reopens the file an interrupted run wrote, cut back to its first
  // *resume_at bytes (a checkpoint's mark), to append from there; throws OutputError if
  // it is shorter. Without, creates the file and writes the header.
  CsvFile(std::string path, const std::string& header, std::optional<uint64_t> resume_at = std::nullopt);
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  void row(const std::string& line);
  // Forces the rows to the disk (fsync) and returns the file's length in bytes.
  uint64_t sync();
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
