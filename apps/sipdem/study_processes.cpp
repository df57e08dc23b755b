#include "study_processes.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace sipdem::cli {

namespace {

pid_t start(const ChildJob& job) {
  std::vector<char*> argv;
  for (const std::string& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!job.log.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, job.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  }
  if (!job.out.empty())
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, job.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) throw std::runtime_error("cannot start " + job.argv[0] + ": " + std::strerror(err));
  return pid;
}

int exit_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

}  // namespace

int run_child(const ChildJob& job) {
  const pid_t pid = start(job);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  return exit_code(status);
}

std::vector<int> run_children(const std::vector<ChildJob>& jobs, int parallel, const ChildEvents& events) {
  const auto& stop = events.stop;
  const auto& done = events.done;
  std::vector<int> codes(jobs.size(), not_started);
  std::vector<std::pair<pid_t, size_t>> running;
  size_t next = 0;
  bool forwarded = false;
  while ((next < jobs.size() && !stop()) || !running.empty()) {
    if (const int sig = stop(); sig == SIGTERM && !forwarded) {
      for (const auto& [pid, i] : running) kill(pid, SIGTERM);
      forwarded = true;
    }
    while (next < jobs.size() && !stop() && static_cast<int>(running.size()) < parallel) {
      try {
        running.emplace_back(start(jobs[next]), next);
        events.started(next);
      } catch (const std::runtime_error&) {
        codes[next] = 127;
        done(next, 127);
      }
      ++next;
    }
    // Each child is polled by its own pid: waitpid(-1) could reap processes that a
    // library (MPI) started in this process.
    bool reaped = false;
    for (size_t r = 0; r < running.size();) {
      int status = 0;
      if (waitpid(running[r].first, &status, WNOHANG) == running[r].first) {
        codes[running[r].second] = exit_code(status);
        done(running[r].second, codes[running[r].second]);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(r));
        reaped = true;
      } else {
        ++r;
      }
    }
    if (!reaped && !running.empty()) {
      events.tick();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  return codes;
}

}  // namespace sipdem::cli
