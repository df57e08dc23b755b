#pragma once
// Child processes for `sipdem study`: every case is an ordinary `sipdem run` in its own
// process, so a case that crashes or blows up costs that case only, and its console
// output goes to its own log file.
#include <functional>
#include <string>
#include <vector>

namespace sipdem::cli {

struct ChildJob {
  std::vector<std::string> argv;  // argv[0] is looked up in PATH unless it holds a '/'
  std::string log;                // stdout and stderr go here; empty = the study's own
  std::string out;                // if set, stdout goes here instead (stderr still to log)
};

// Runs one job to its end; returns its exit code (128 + signal if it was killed).
// Throws std::runtime_error if it cannot be started.
int run_child(const ChildJob& job);

// Exit code of a job that was never started because the study was asked to stop.
inline constexpr int not_started = -1;

// What run_children reports, and how it is asked to stop.
struct ChildEvents {
  std::function<void(size_t)> started;    // job i has started
  std::function<void(size_t, int)> done;  // job i has ended with this exit code
  std::function<int()> stop;              // a signal once the study is asked to stop, else 0
  std::function<void()> tick;             // every poll (about 20 a second) while jobs run
};

// Runs the jobs with at most `parallel` at once. A job that cannot be started ends with
// code 127. Once `stop()` returns a signal, no job is started and, for SIGTERM, the
// running ones are sent it too (a Ctrl-C reaches them through the terminal already), so
// that none outlives the study; they are waited for. Returns the exit codes in job order.
std::vector<int> run_children(const std::vector<ChildJob>& jobs, int parallel, const ChildEvents& events);

}  // namespace sipdem::cli
