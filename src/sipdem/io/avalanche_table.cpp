#include "sipdem/io/avalanche_table.hpp"

#include <fmt/format.h>

#include "sipdem/io/avalanche_plots.hpp"
#include "sipdem/io/output_files.hpp"
#include "sipdem/scenario/arch.hpp"

namespace sipdem {

namespace {

std::string cell(const std::optional<double>& v) { return v ? fmt::format("{:.9g}", *v) : ""; }

}  // namespace

std::string avalanches_csv(const std::vector<Avalanche>& avalanches) {
  std::string s = std::string(avalanches_header) + "\n";
  for (size_t k = 0; k < avalanches.size(); ++k) {
    const Avalanche& a = avalanches[k];
    const ArchMeasures m = arch_measures(a.arch);
    s += fmt::format("{},{},{},{},{},{},{},{},{}\n", k, a.start, a.end, a.size, a.end - a.start, a.clog_duration, m.size,
                     cell(m.span), cell(m.height));
  }
  return s;
}

std::string arch_csv(const std::vector<ArchGrain>& arch) {
  std::string s = std::string(arch_header) + "\n";
  for (size_t k = 0; k < arch.size(); ++k)
    s += fmt::format("{},{},{:.9g},{:.9g},{:.9g}\n", k, arch[k].id, arch[k].x, arch[k].y, arch[k].angle);
  return s;
}

std::string arch_file_name(size_t k) { return fmt::format("arches/{:04d}.csv", k); }

void write_clogging_outputs(const std::string& dir, const RunResult& res) {
  write_file_atomically(dir + "/avalanches.csv", avalanches_csv(res.avalanches));
  make_output_dir(dir + "/arches");
  for (size_t k = 0; k < res.avalanches.size(); ++k)
    write_file_atomically(dir + "/" + arch_file_name(k), arch_csv(res.avalanches[k].arch));
  write_file_atomically(dir + "/avalanche_sizes.svg", avalanche_sizes_svg(res.avalanches));
  write_file_atomically(dir + "/avalanche_series.svg", avalanche_series_svg(res.avalanches, res.exit_times));
}

}  // namespace sipdem
