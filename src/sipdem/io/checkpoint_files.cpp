#include "sipdem/io/checkpoint_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "sipdem/io/output_files.hpp"

namespace sipdem {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view prefix = "checkpoint_", suffix = ".sdck";

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw OutputError(fmt::format("cannot {} {}: {}", what, path, std::strerror(errno)));
}

bool is_checkpoint_name(const std::string& name) {
  return name.size() > prefix.size() + suffix.size() && name.starts_with(prefix) && name.ends_with(suffix);
}

// Writes all of `bytes` to a new file and fsyncs it before closing.
void write_durably(const std::string& path, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", path);
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      errno = err;
      fail("write", path);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    errno = err;
    fail("sync", path);
  }
  if (::close(fd) != 0) fail("close", path);
}

}  // namespace

void sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("open", path);
  const bool ok = ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  errno = err;
  if (!ok) fail("sync", path);
}

std::string save_checkpoint(const std::string& dir, int64_t step, const std::string& bytes) {
  const std::string path = fmt::format("{}/{}{:012d}{}", dir, prefix, step, suffix);
  const std::string tmp = path + ".tmp";
  write_durably(tmp, bytes);
  // The oldest go before the new one takes its name, so a run killed at any moment leaves
  // at most checkpoints_kept of them, the newest whole one among them.
  const std::vector<std::string> all = list_checkpoints(dir);
  for (size_t i = checkpoints_kept - 1; i < all.size(); ++i) {
    std::error_code ec;
    fs::remove(all[i], ec);
    if (ec) throw OutputError(fmt::format("cannot remove the old checkpoint {}: {}", all[i], ec.message()));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename into place", path);
  sync_file(dir);  // the rename itself reaches the disk
  return path;
}

std::vector<std::string> list_checkpoints(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file() && is_checkpoint_name(it->path().filename().string())) out.push_back(it->path().string());
  // The step is zero-padded, so the names sort by step.
  std::sort(out.begin(), out.end(), std::greater<>());
  return out;
}

std::string read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("open", path);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail("read", path);
  return bytes;
}

std::optional<Checkpoint> newest_valid_checkpoint(const std::string& dir, uint64_t fingerprint,
                                                  std::vector<std::string>& refused, std::string& path) {
  for (const std::string& p : list_checkpoints(dir)) {
    try {
      Checkpoint cp = decode_checkpoint(read_file_bytes(p), fingerprint);
      path = p;
      return cp;
    } catch (const DecodeError& e) {
      refused.push_back(p + ": " + e.what());
    } catch (const OutputError& e) {
      refused.push_back(e.what());
    }
  }
  return std::nullopt;
}

std::string outputs_short_of(const std::string& dir, const Checkpoint& cp, const std::string& cp_path) {
  for (const OutputMark& m : cp.outputs) {
    std::error_code ec;
    const auto size = fs::file_size(dir + "/" + m.name, ec);
    if (ec || size < m.bytes)
      return fmt::format("{}/{} {} the {} bytes recorded in {}", dir, m.name,
                         ec ? "is missing, expected" : "is shorter than", m.bytes, cp_path);
  }
  return "";
}

}  // namespace sipdem
