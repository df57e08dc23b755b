#include "sipdem/io/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <string>

#include <fmt/format.h>

namespace sipdem {

ProgressPrinter::ProgressPrinter(std::FILE* out, double end_time)
    : out_(out), tty_(isatty(fileno(out)) != 0), end_time_(end_time), start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

void ProgressPrinter::update(const Progress& p) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (tty_ ? 0.5 : 5.0)) return;
  const double sps = (p.steps - last_steps_) / since;
  const double sim = p.t - last_t_;
  if (sim > 0) wall_per_sim_ = wall_per_sim_ > 0 ? 0.7 * wall_per_sim_ + 0.3 * since / sim : since / sim;
  last_print_ = now;
  last_steps_ = p.steps;
  last_t_ = p.t;

  const double fraction = p.inserted > 0 ? static_cast<double>(p.discharged) / p.inserted : 0.0;
  std::string eta = "ETA after opening";
  if (p.phase == Phase::discharge && p.discharged > 0 && p.t > p.t_open) {
    const double rate = p.discharged / (p.t - p.t_open);  // particles per simulated second
    const double sim_left = std::min(p.in_bed / rate, end_time_ - p.t);
    eta = fmt::format("ETA {:.0f} s", sim_left * wall_per_sim_);
  }
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const std::string line = fmt::format("{:<9} t = {:7.3f} s  discharged {:5.1f} %  {:7.0f} steps/s  {:6.0f} s elapsed  {}",
                                       to_string(p.phase), p.t, 100.0 * fraction, sps, elapsed, eta);
  if (tty_) {
    fmt::print(out_, "\r{:<110}", line);
    drawn_ = true;
  } else {
    fmt::print(out_, "{}\n", line);
  }
  std::fflush(out_);
}

void ProgressPrinter::finish() {
  if (drawn_) fmt::print(out_, "\n");
  drawn_ = false;
}

}  // namespace sipdem
