// The one training loop of every method: CEC's Trainer (trainer.h) and the baselines'
// BaselineTrainer (cec/baselines/baseline_trainer.h) derive from it and supply what differs, one
// update, the columns of a metrics.csv row and the contents of a checkpoint. The loop owns what is
// the same: the steps of a run in its folder (run_dir/metrics.csv, run_dir/checkpoints/step_<N>.pt),
// a metrics row every log_every steps and at the end, a checkpoint every checkpoint_every steps and
// at the end (pruned to the newest keep_checkpoints), the throughput since the previous row, the
// run's wall time across resumes, and the progress bar.
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "cec/train/metrics_log.h"

namespace cec::train {

struct LoopCadence {
  int64_t steps = 0;             // train until this many steps are done
  int64_t log_every = 1;         // a metrics row every this many steps (and at the end)
  int64_t checkpoint_every = 1;  // a checkpoint every this many steps (and at the end)
  int64_t keep_checkpoints = 0;  // keep the newest N checkpoints; 0 keeps all
  bool tensorboard = true;       // the rows also as TensorBoard scalars (MetricsLog::add_tensorboard)
};

class TrainingLoop {
 public:
  virtual ~TrainingLoop() = default;
  TrainingLoop(const TrainingLoop&) = delete;
  TrainingLoop& operator=(const TrainingLoop&) = delete;

  int64_t steps_done() const { return step_; }
  const std::string& run_dir() const { return run_dir_; }
  std::string checkpoint_dir() const;
  std::string metrics_path() const;

 protected:
  explicit TrainingLoop(std::string run_dir);

  // Trains until cadence.steps steps are done. Each step: loop_step(); then on the lead (the one
  // process of a run, rank 0 of a data-parallel job) a row when the cadence says so or
  // loop_forces_row() does, a checkpoint when the cadence says so, the progress bar; then, on
  // every process, loop_after_step(). metrics.csv is opened at the first row: a resumed run's file
  // keeps the rows up to the step it resumed from.
  void run_loop(const LoopCadence& cadence, bool lead, const std::string& progress_label);

  // One update; advances step_ by one. Returns the work it trained on, in the unit of the row's
  // throughput column (CEC: valid tokens; a baseline: samples).
  virtual double loop_step() = 0;
  // Lead only, after the step: true when this step must have a row (CEC: a validation ran).
  virtual bool loop_forces_row(bool final_step) {
    (void)final_step;
    return false;
  }
  // The header of metrics.csv ("step,..."), asked once, at the first row.
  virtual std::string loop_header() = 0;
  // Appends step_'s row: per_s = work per second since the previous row, elapsed_s = run wall time.
  virtual void loop_row(MetricsLog& log, double per_s, double elapsed_s) = 0;
  // Writes step_'s checkpoint to `path` (the loop made the folder and prunes after).
  virtual void loop_save(const std::string& path) = 0;
  // The progress bar's text after the rate (for example "loss 0.41").
  virtual std::string loop_progress() const = 0;
  virtual void loop_after_step() {}

  // step_'s checkpoint through loop_save, then the folder pruned to `keep` (0 keeps all).
  void save_step_checkpoint(int64_t keep);
  // The newest checkpoint of checkpoint_dir(), if any.
  std::optional<std::string> newest_checkpoint() const;
  // Call after restoring a checkpoint of `step` written after `elapsed_s` seconds of the run.
  void resumed_at(int64_t step, double elapsed_s);
  // The run's wall time: the restored checkpoint's and this process's.
  double elapsed_s() const;

  int64_t step_ = 0;

 private:
  std::string run_dir_;
  bool resumed_ = false;
  double elapsed_before_s_ = 0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace cec::train
