#include "sipdem/io/avalanche_table.hpp"

#include <fmt/format.h>

namespace sipdem {

std::string avalanches_csv(const std::vector<Avalanche>& avalanches) {
  std::string s = std::string(avalanches_header) + "\n";
  for (size_t k = 0; k < avalanches.size(); ++k) {
    const Avalanche& a = avalanches[k];
    s += fmt::format("{},{},{},{},{},{}\n", k, a.start, a.end, a.size, a.end - a.start, a.clog_duration);
  }
  return s;
}

}  // namespace sipdem
