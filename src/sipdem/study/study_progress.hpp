#pragma once
// Progress of a study's jobs for the console: elapsed time, the jobs running and an ETA.
// A job's expected run time is the mean of the finished jobs most like it (same kind,
// configuration and shape, else the same kind and shape, ...; never a job of another
// kind): a triangle case takes several times a circle's, and a probe is not a case.
#include <optional>
#include <string>
#include <vector>

namespace sipdem::study {

// What a job is, for comparing run times: "case" or "probe", the fidelity configuration
// (empty for other studies) and the shape.
struct StudyJobKind {
  std::string kind, configuration, shape;
};

class StudyProgress {
 public:
  StudyProgress(std::vector<std::string> names, std::vector<StudyJobKind> kinds, int parallel);

  void started(size_t job, double now);  // times in seconds from any fixed origin
  void finished(size_t job, double now);

  // The expected run time of a job, or nothing before a job of its kind has finished.
  std::optional<double> expected_duration(size_t job) const;
  // Seconds until every job has finished, the queued ones started in order as slots free
  // up; nothing while some job has no expected run time.
  std::optional<double> eta(double now) const;
  // "3m12s elapsed, 2 running (a 1m05s, b 40s), ETA 9m40s"
  std::string status(double now) const;
  double duration(size_t job) const { return finished_at_[job] - started_at_[job]; }

 private:
  std::vector<std::string> names_;
  std::vector<StudyJobKind> kinds_;
  int parallel_;
  double origin_ = -1.0;
  std::vector<double> started_at_, finished_at_;  // < 0: not yet
};

// "45s", "3m12s", "1h05m".
std::string format_duration(double seconds);

}  // namespace sipdem::study
