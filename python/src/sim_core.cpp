#include "sim_core.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "sipdem/io/checkpoint_files.hpp"
#include "sipdem/io/output_dir.hpp"

namespace sipdem::python {

SimCore::SimCore(const ResolvedCase& c, const std::string& dir, int threads)
    : c_(c), dir_(dir), threads_(thread_choice(threads > 0 ? threads : c.def.simulation.threads, omp_get_num_procs())),
      fingerprint_(case_fingerprint(c)) {
  if (!dir_.empty()) c_.def.output.dir = dir_;
}

SimCore::SimCore(const ResolvedCase& c, const std::string& dir, bool force, int threads) : SimCore(c, dir, threads) {
  if (!dir_.empty()) {
    const std::vector<std::string> entries = output_dir_entries(dir_);
    if (!entries.empty() && !force)
      throw OutputError(fmt::format("out={}: the output directory is not empty ({} entries, e.g. {}); expected a new "
                                    "or empty directory: pass force=True to overwrite it, resume it with "
                                    "Simulation.resume, or choose another directory",
                                    dir_, entries.size(), entries.front()));
    if (!entries.empty()) remove_previous_outputs(dir_);
    out_ = std::make_unique<RunOutputs>(dir_, c_);
  }
  st_ = start_run(c_);
  attach();
}

std::unique_ptr<SimCore> SimCore::resume(const ResolvedCase& c, const std::string& dir, int threads) {
  std::unique_ptr<SimCore> s(new SimCore(c, dir, threads));
  std::vector<std::string> refused;
  std::string from;
  std::optional<Checkpoint> cp = newest_valid_checkpoint(dir, s->fingerprint_, refused, from);
  if (!cp)
    throw OutputError(fmt::format("resume {}: no usable checkpoint of this case{}{}", dir, refused.empty() ? "" : ": ",
                                  refused.empty() ? "" : refused.front()));
  if (const std::string shortfall = outputs_short_of(dir, *cp, from); !shortfall.empty())
    throw OutputError(fmt::format("resume {}: {}: the outputs do not belong to this checkpoint", dir, shortfall));
  s->out_ = std::make_unique<RunOutputs>(dir, s->c_, &cp->outputs);
  s->st_ = std::move(cp->state);
  s->attach();
  return s;
}

void SimCore::attach() {
  cb_.series = [this](const SeriesRow& r) { series_.push_back(r); };
  cb_.exit = [this](const ExitEvent& e) { exits_.push_back(e); };
  if (out_) out_->attach(cb_);
}

void SimCore::advance(int64_t n) {
  if (st_.done || n <= 0) return;
  const auto t0 = std::chrono::steady_clock::now();
  advance_run_on_threads(st_, c_, cb_, n, threads_);
  wall_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (st_.done) finish();
}

int64_t SimCore::steps_to(double t) const {
  if (st_.done || st_.world.time >= t) return 0;
  return std::max<int64_t>(1, static_cast<int64_t>(std::ceil((t - st_.world.time) / c_.dt - 1e-9)));
}

nlohmann::json SimCore::summary() const {
  const RunInfo info = run_info(wall_, threads_, static_cast<int>(c_.def.particles.count * c_.decoration.subspheres.size()));
  return summary_json(c_, st_.result, info);
}

void SimCore::finish() {
  if (finished_ || !out_) return;
  finished_ = true;
  const RunInfo info = run_info(wall_, threads_, static_cast<int>(c_.def.particles.count * c_.decoration.subspheres.size()));
  int averaged = 0;
  out_->finish(c_, st_.result, info, averaged);
}

std::string SimCore::checkpoint(const std::string& dir) {
  const std::string where = dir.empty() ? dir_ : dir;
  if (where.empty()) throw OutputError("checkpoint: this simulation has no output directory; pass one");
  make_output_dir(where);
  const std::vector<OutputMark> marks = out_ && where == dir_ && !finished_ ? out_->sync() : std::vector<OutputMark>{};
  return save_checkpoint(where, st_.result.steps, encode_checkpoint(fingerprint_, st_, marks));
}

std::string SimCore::render(Colouring colour) const {
  const FrameOutput view("", c_);
  const RunResult& r = st_.result;
  const FrameInfo f{st_.next_frame_index, st_.world.time, st_.phase, r.t_open, r.discharged, r.inserted};
  return snapshot_png(view.scene(st_.world, f), colour);
}

}  // namespace sipdem::python
