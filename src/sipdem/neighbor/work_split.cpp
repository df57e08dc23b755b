#include "sipdem/neighbor/work_split.hpp"

#include <algorithm>

#include <omp.h>

namespace sipdem {

namespace {
long boundary(const std::vector<int64_t>& work_prefix, long n, int part, int parts) {
  if (part <= 0) return 0;
  if (part >= parts) return n;
  const bool weighed = work_prefix.size() == static_cast<size_t>(n) + 1 && work_prefix.back() > 0;
  if (!weighed) return n * part / parts;
  const int64_t target = (work_prefix.back() * part + parts - 1) / parts;
  return std::lower_bound(work_prefix.begin(), work_prefix.end(), target) - work_prefix.begin();
}
}  // namespace

HostRange work_range(const std::vector<int64_t>& work_prefix, long n, int part, int parts) {
  return {boundary(work_prefix, n, part, parts), boundary(work_prefix, n, part + 1, parts)};
}

HostRange thread_work_range(const std::vector<int64_t>& work_prefix, long n) {
  return work_range(work_prefix, n, omp_get_thread_num(), omp_get_num_threads());
}

}  // namespace sipdem
