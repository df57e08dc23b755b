#include "sipdem/neighbor/work_split.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <omp.h>

namespace sipdem {

namespace {
constexpr double adapt_rate = 0.1;   // fraction of the way to the new shares taken per pass
constexpr double least_share = 0.1;  // of an equal share: a stalled pass moves no thread out

const std::vector<double>& shares(const HostWork& work, HostPass pass) {
  return work.share[static_cast<size_t>(pass)];
}

// Whether the prefix weighs these n hosts (else the shares are of the host count).
bool weighed(const HostWork& work, long n) {
  return work.prefix.size() == static_cast<size_t>(n) + 1 && work.prefix.back() > 0;
}

// The shares of the parts before `part`.
double shares_before(const std::vector<double>& share, int part) {
  return std::accumulate(share.begin(), share.begin() + part, 0.0);
}

long boundary(const HostWork& work, long n, int part, int parts, HostPass pass) {
  if (part <= 0) return 0;
  if (part >= parts) return n;
  const std::vector<int64_t>& p = work.prefix;
  const std::vector<double>& share = shares(work, pass);
  const bool shared = share.size() == static_cast<size_t>(parts);
  if (!weighed(work, n))
    return shared ? std::clamp(static_cast<long>(std::floor(n * shares_before(share, part))), 0L, n)
                  : n * part / parts;
  const int64_t target = shared ? static_cast<int64_t>(std::ceil(p.back() * shares_before(share, part)))
                                : (p.back() * part + parts - 1) / parts;
  return std::lower_bound(p.begin(), p.end(), target) - p.begin();
}
}  // namespace

PassTimes::PassTimes() : seconds(static_cast<size_t>(omp_get_max_threads()), 0.0) {}

double PassTimes::start() const { return omp_get_wtime(); }

void PassTimes::stop(double started) {
  const int t = omp_get_thread_num();
  if (t == 0) threads = omp_get_num_threads();
  if (static_cast<size_t>(t) < seconds.size()) seconds[static_cast<size_t>(t)] = omp_get_wtime() - started;
}

void HostWork::adapt(HostPass pass, const PassTimes& times, long n) {
  std::vector<double>& shares_now = share[static_cast<size_t>(pass)];
  const int parts = times.threads;
  if (parts < 2 || static_cast<size_t>(parts) > times.seconds.size()) {
    shares_now.clear();
    return;
  }
  if (shares_now.size() != static_cast<size_t>(parts)) shares_now.assign(static_cast<size_t>(parts), 1.0 / parts);
  const bool by_work = weighed(*this, n);
  std::vector<double> rate(static_cast<size_t>(parts));
  for (int k = 0; k < parts; ++k) {
    const HostRange r = work_range(*this, n, k, parts, pass);
    const double work = by_work ? static_cast<double>(prefix[static_cast<size_t>(r.end)] -
                                                      prefix[static_cast<size_t>(r.begin)])
                                : static_cast<double>(r.end - r.begin);
    const double t = times.seconds[static_cast<size_t>(k)];
    if (work <= 0.0 || t <= 0.0) return;  // nothing measured for this thread
    rate[static_cast<size_t>(k)] = work / t;
  }
  const double total_rate = std::accumulate(rate.begin(), rate.end(), 0.0);
  double sum = 0.0;
  for (int k = 0; k < parts; ++k) {
    double& s = shares_now[static_cast<size_t>(k)];
    s += adapt_rate * (rate[static_cast<size_t>(k)] / total_rate - s);
    s = std::max(s, least_share / parts);
    sum += s;
  }
  for (double& s : shares_now) s /= sum;
}

HostRange work_range(const HostWork& work, long n, int part, int parts, HostPass pass) {
  return {boundary(work, n, part, parts, pass), boundary(work, n, part + 1, parts, pass)};
}

HostRange thread_work_range(const HostWork& work, long n, HostPass pass) {
  return work_range(work, n, omp_get_thread_num(), omp_get_num_threads(), pass);
}

}  // namespace sipdem
