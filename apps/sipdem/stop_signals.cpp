#include "stop_signals.hpp"

#include <unistd.h>

#include <csignal>

namespace sipdem::cli {

namespace {

volatile std::sig_atomic_t requested = 0;

// Async-signal-safe: stores the signal, or leaves at once on a second SIGINT.
extern "C" void on_stop(int sig) {
  if (requested != 0 && sig == SIGINT) _exit(128 + SIGINT);
  requested = sig;
}

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // file writes in progress continue instead of failing with EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int stop_signal() { return requested; }

}  // namespace sipdem::cli
