#include "sipdem/io/output_dir.hpp"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "sipdem/io/output_files.hpp"

namespace sipdem {

namespace fs = std::filesystem;

namespace {
bool written_by_a_run(const std::string& name) {
  // Prefixes, so that the frame writer's companions (particles.pvd and frames/,
  // subspheres.pvd, fields_mean.vti, ...) and temporary files are covered too.
  static const std::vector<std::string> prefixes = {"summary.json", "discharge.csv", "series.csv", "checkpoint_",
                                                    "particles",    "subspheres",    "walls.vtp",  "fields",
                                                    "frames",       "snapshots",     "movie"};  // movie.*: sipdem render
  return std::any_of(prefixes.begin(), prefixes.end(), [&](const std::string& p) { return name.starts_with(p); });
}
}  // namespace

std::vector<std::string> output_dir_entries(const std::string& dir) {
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (st.type() == fs::file_type::not_found) return {};
  if (!fs::is_directory(st))
    throw OutputError(fmt::format("output directory {} exists and is not a directory: choose another --out", dir));
  std::vector<std::string> names;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    names.push_back(it->path().filename().string());
  if (ec) throw OutputError(fmt::format("cannot list output directory {}: {}", dir, ec.message()));
  std::sort(names.begin(), names.end());
  return names;
}

void remove_previous_outputs(const std::string& dir) {
  for (const std::string& name : output_dir_entries(dir)) {
    if (!written_by_a_run(name)) continue;
    const fs::path p = fs::path(dir) / name;
    std::error_code ec;
    fs::remove_all(p, ec);
    if (ec) throw OutputError(fmt::format("cannot remove {} (--force): {}", p.string(), ec.message()));
  }
}

}  // namespace sipdem
