// The one training loop.
#include "cec/train/training_loop.h"

#include <algorithm>
#include <filesystem>

#include "cec/core/fs.h"
#include "cec/core/progress.h"
#include "cec/train/checkpoint.h"

namespace cec::train {

TrainingLoop::TrainingLoop(std::string run_dir) : run_dir_(std::move(run_dir)), start_(std::chrono::steady_clock::now()) {}

std::string TrainingLoop::checkpoint_dir() const { return (std::filesystem::path(run_dir_) / "checkpoints").string(); }
std::string TrainingLoop::metrics_path() const { return (std::filesystem::path(run_dir_) / "metrics.csv").string(); }

double TrainingLoop::elapsed_s() const {
  return elapsed_before_s_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void TrainingLoop::resumed_at(int64_t step, double elapsed_s) {
  step_ = step;
  elapsed_before_s_ = elapsed_s;
  start_ = std::chrono::steady_clock::now();
  resumed_ = true;
}

std::optional<std::string> TrainingLoop::newest_checkpoint() const { return latest_checkpoint(checkpoint_dir()); }

void TrainingLoop::save_step_checkpoint(int64_t keep) {
  core::ensure_dir(checkpoint_dir());
  loop_save(checkpoint_path(checkpoint_dir(), step_));
  prune_checkpoints(checkpoint_dir(), keep);
}

void TrainingLoop::run_loop(const LoopCadence& cadence, bool lead, const std::string& progress_label) {
  if (lead) core::ensure_dir(run_dir_);
  const int64_t keep_rows_up_to = resumed_ ? step_ : -1;
  std::unique_ptr<MetricsLog> metrics;
  std::unique_ptr<core::Progress> progress;
  if (lead) progress = std::make_unique<core::Progress>(progress_label, cadence.steps, "steps");
  double window_start = elapsed_s();
  double window_work = 0;
  while (step_ < cadence.steps) {
    window_work += loop_step();
    const bool final_step = step_ == cadence.steps;
    if (lead) {
      const bool forced = loop_forces_row(final_step);
      if (step_ % cadence.log_every == 0 || final_step || forced) {
        if (!metrics) {
          metrics = std::make_unique<MetricsLog>(metrics_path(), keep_rows_up_to, loop_header());
          if (cadence.tensorboard) metrics->add_tensorboard(run_dir_);
        }
        const double now = elapsed_s();
        loop_row(*metrics, window_work / std::max(now - window_start, 1e-9), now);
        window_start = now;
        window_work = 0;
      }
      if (step_ % cadence.checkpoint_every == 0 || final_step) save_step_checkpoint(cadence.keep_checkpoints);
      progress->update(step_, loop_progress());
    }
    loop_after_step();
  }
  if (progress) progress->finish();
}

}  // namespace cec::train
