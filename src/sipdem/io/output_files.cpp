#include "sipdem/io/output_files.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

namespace sipdem {

namespace {
[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw OutputError(fmt::format("cannot {} {}: {}", what, path, std::strerror(errno)));
}
}  // namespace

CsvFile::CsvFile(std::string path, const std::string& header, std::optional<uint64_t> resume_at)
    : path_(std::move(path)) {
  if (!resume_at) {
    f_ = std::fopen(path_.c_str(), "w");
    if (!f_) fail("create", path_);
    row(header);
    return;
  }
  const uint64_t keep_bytes = *resume_at;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path_, ec);
  if (ec) throw OutputError(fmt::format("cannot resume {}: {}", path_, ec.message()));
  if (size < keep_bytes)
    throw OutputError(fmt::format("cannot resume {}: it holds {} bytes, fewer than the {} of the checkpoint; "
                                  "the outputs do not belong to this checkpoint: start again with --force",
                                  path_, size, keep_bytes));
  std::filesystem::resize_file(path_, keep_bytes, ec);
  if (ec) throw OutputError(fmt::format("cannot cut {} back to the checkpoint: {}", path_, ec.message()));
  f_ = std::fopen(path_.c_str(), "a");
  if (!f_) fail("open", path_);
}

uint64_t CsvFile::sync() {
  if (std::fflush(f_) != 0 || ::fsync(fileno(f_)) != 0) fail("sync", path_);
  struct stat st {};
  if (::fstat(fileno(f_), &st) != 0) fail("measure", path_);
  return static_cast<uint64_t>(st.st_size);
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
