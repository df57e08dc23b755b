#include "sipdem/io/output_files.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

namespace sipdem {

namespace {
[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw OutputError(fmt::format("cannot {} {}: {}", what, path, std::strerror(errno)));
}
}  // namespace

CsvFile::CsvFile(std::string path, const std::string& header) : path_(std::move(path)) {
  f_ = std::fopen(path_.c_str(), "w");
  if (!f_) fail("create", path_);
  row(header);
}

CsvFile::~CsvFile() {
  if (f_) std::fclose(f_);
}

void CsvFile::row(const std::string& line) {
  if (std::fputs(line.c_str(), f_) < 0 || std::fputc('\n', f_) == EOF || std::fflush(f_) != 0) fail("write", path_);
}

void CsvFile::close() {
  if (f_ && std::fclose(f_) != 0) {
    f_ = nullptr;
    fail("close", path_);
  }
  f_ = nullptr;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) fail("create", tmp);
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) fail("write", tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename into place", path);
}

void make_output_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(fmt::format("cannot create output directory {}: {}", dir, ec.message()));
}

}  // namespace sipdem
