#pragma once
// SIGINT and SIGTERM during `run`: the handler only records the signal; the run loop
// sees it between chunks of steps, writes a checkpoint, flushes the outputs and exits
// with 128 + the signal number (130 for SIGINT, 143 for SIGTERM). A second SIGINT
// while that happens exits at once (the last complete checkpoint stays valid).
namespace sipdem::cli {

void install_stop_handlers();

// The signal that asked the run to stop, or 0.
int stop_signal();

// The exit code for a run stopped by signal `sig`: 128 + sig, the shell's convention.
inline int exit_code_for_signal(int sig) { return 128 + sig; }

}  // namespace sipdem::cli
