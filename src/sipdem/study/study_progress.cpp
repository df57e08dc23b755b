#include "sipdem/study/study_progress.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>

#include <fmt/format.h>

namespace sipdem::study {

namespace {

// From the most to the least alike: a job's run time is estimated from the first rung
// that holds a finished job. A probe takes a small part of a case's time, so jobs of two
// kinds are never alike.
bool alike(const StudyJobKind& a, const StudyJobKind& b, int rung) {
  if (a.kind != b.kind) return false;
  switch (rung) {
    case 0: return a.configuration == b.configuration && a.shape == b.shape;
    case 1: return a.shape == b.shape;
    case 2: return a.configuration == b.configuration;
    default: return true;
  }
}

}  // namespace

StudyProgress::StudyProgress(std::vector<std::string> names, std::vector<StudyJobKind> kinds, int parallel)
    : names_(std::move(names)), kinds_(std::move(kinds)), parallel_(std::max(1, parallel)),
      started_at_(names_.size(), -1.0), finished_at_(names_.size(), -1.0) {}

void StudyProgress::started(size_t job, double now) {
  if (origin_ < 0) origin_ = now;
  started_at_[job] = now;
}

void StudyProgress::finished(size_t job, double now) {
  if (started_at_[job] < 0) started_at_[job] = now;  // a job that could not start
  finished_at_[job] = now;
}

std::optional<double> StudyProgress::expected_duration(size_t job) const {
  for (int rung = 0; rung <= 3; ++rung) {
    double sum = 0.0;
    int n = 0;
    for (size_t k = 0; k < names_.size(); ++k)
      if (finished_at_[k] >= 0 && alike(kinds_[job], kinds_[k], rung)) {
        sum += duration(k);
        ++n;
      }
    if (n > 0) return sum / n;
  }
  return std::nullopt;
}

std::optional<double> StudyProgress::eta(double now) const {
  // Each slot frees when its running job is expected to end; queued jobs take the
  // earliest free slot in turn.
  std::priority_queue<double, std::vector<double>, std::greater<>> slot_free;
  int running = 0;
  for (size_t k = 0; k < names_.size(); ++k) {
    if (started_at_[k] < 0 || finished_at_[k] >= 0) continue;
    const auto d = expected_duration(k);
    if (!d) return std::nullopt;
    slot_free.push(std::max(0.0, *d - (now - started_at_[k])));
    ++running;
  }
  for (int s = running; s < parallel_; ++s) slot_free.push(0.0);
  double end = 0.0;
  for (size_t k = 0; k < names_.size(); ++k) {
    if (started_at_[k] >= 0) continue;
    const auto d = expected_duration(k);
    if (!d) return std::nullopt;
    const double free = slot_free.top();
    slot_free.pop();
    slot_free.push(free + *d);
  }
  while (!slot_free.empty()) {
    end = std::max(end, slot_free.top());
    slot_free.pop();
  }
  return end;
}

std::string StudyProgress::status(double now) const {
  constexpr size_t named = 3;  // running jobs named; the line stays within a terminal's width
  std::vector<std::string> running;
  size_t count = 0;
  for (size_t k = 0; k < names_.size(); ++k)
    if (started_at_[k] >= 0 && finished_at_[k] < 0 && ++count <= named)
      running.push_back(fmt::format("{} {}", names_[k], format_duration(now - started_at_[k])));
  if (count > named) running.push_back(fmt::format("+{} more", count - named));
  const auto left = eta(now);
  std::string unknown;  // the kind of the first job that has no expected run time yet
  for (size_t k = 0; k < names_.size() && !left && unknown.empty(); ++k)
    if (finished_at_[k] < 0 && !expected_duration(k)) unknown = kinds_[k].kind;
  return fmt::format("{} elapsed, {} running{}, {}", format_duration(origin_ < 0 ? 0.0 : now - origin_), count,
                     running.empty() ? "" : fmt::format(" ({})", fmt::join(running, ", ")),
                     left ? "ETA " + format_duration(*left) : fmt::format("ETA after the first {} finishes", unknown));
}

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s < 60) return fmt::format("{}s", s);
  if (s < 3600) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
}

}  // namespace sipdem::study
