// The imitation trainer: AdamW with the warm-up + cosine schedule and gradient clipping, one
// backward per batch, atomic checkpoints with exact resume, metrics.csv and a progress bar (the
// loop, its rows and checkpoints are the one training loop's, training_loop.h).
#pragma once
#include <torch/torch.h>

#include <functional>
#include <memory>
#include <string>

#include "cec/core/rng.h"
#include "cec/data/batch.h"
#include "cec/dist/grad_sync.h"
#include "cec/dist/group.h"
#include "cec/train/metrics_log.h"
#include "cec/train/trainer_options.h"
#include "cec/train/training_loop.h"
#include "models/cec_policy.h"

namespace cec::train {

struct StepStats {
  int64_t step = 0;  // optimiser steps done after this one
  double loss = 0, lr = 0;
  double grad_norm = 0;  // global L2 norm before clipping
  int64_t tokens = 0;    // valid steps of the batch (of all ranks' shares in a distributed job)
  double comm_wait_s = 0;  // distributed: time spent waiting for the gradient all-reduce
};

class Trainer : public TrainingLoop {
 public:
  // Moves the policy to options.device and builds AdamW over its parameters. run_dir receives
  // metrics.csv and checkpoints/ (created on demand). The caller seeds parameter initialisation
  // (torch::manual_seed) before building the policy; the trainer's own Rng derives from
  // options.seed.
  Trainer(models::CecPolicy policy, TrainerOptions options, std::string run_dir);

  // Makes this trainer one replica of a data-parallel job (call before resume and run): the
  // parameters are broadcast from rank 0 and compared; each step's loss is the mean over the valid
  // steps of all ranks' batches (each rank passes its own share), gradients are summed over ranks
  // by a dist::GradientSync, and every rank takes the same AdamW step. Only rank 0 writes
  // metrics.csv and checkpoints, validates and shows progress. Random draws of step s (the
  // trainer's Rng: augmentations) come from (seed, s, rank), so a resumed job continues exactly.
  void set_group(std::shared_ptr<dist::Group> group);
  bool is_lead() const { return !group_ || group_->is_lead(); }

  // Restores the newest checkpoint of run_dir/checkpoints (model, AdamW, step, RNGs, the
  // source's position). Returns false, changing nothing, when there is none. Distributed: rank 0
  // reads the file and broadcasts its bytes, so the other ranks need no shared file system.
  bool resume(data::BatchSource& source);

  // One optimiser step on `batch`: loss over all chunks, backward, clip, AdamW at the scheduled
  // rate. A non-finite loss or gradient throws cec::Error naming the step and the batch's sources,
  // before any parameter changes.
  StepStats step(const data::Batch& batch);

  // Held-out batches for the validation loss: batch(i) must return the same batch for the same i
  // (SequenceLoader::make_batch). Without it, metrics.csv's val_loss column stays empty.
  void set_validation(std::function<data::Batch(int64_t)> batch);
  // TensorBoard scalars beside metrics.csv (MetricsLog::add_tensorboard: events files in run_dir);
  // on by default.
  void set_tensorboard(bool on) { tensorboard_ = on; }
  // Mean NLL per valid step over validation batches 0 .. validate_batches - 1, without autograd,
  // in eval mode, with the run's cross_episodic setting; NaN without validation batches.
  double validation_loss();

  // Trains until options.steps_to_train() steps are done, logging every log_every steps,
  // checkpointing every checkpoint_every steps and at the end. after_step (optional) runs after
  // each step's logging and checkpointing.
  void run(data::BatchSource& source, const std::function<void(const StepStats&)>& after_step = {});

  // Writes checkpoints/step_<N>.pt for the current step (and prunes to keep_checkpoints).
  void save_checkpoint(const data::BatchSource& source);

  models::CecPolicy& policy() { return policy_; }
  torch::optim::AdamW& optimizer() { return *optimizer_; }
  core::Rng& rng() { return rng_; }
  const TrainerOptions& options() const { return options_; }

 private:
  // The one loop's hooks (training_loop.h).
  double loop_step() override;
  bool loop_forces_row(bool final_step) override;
  std::string loop_header() override { return MetricsLog::kHeader; }
  void loop_row(MetricsLog& log, double per_s, double elapsed_s) override;
  void loop_save(const std::string& path) override;
  std::string loop_progress() const override;
  void loop_after_step() override;

  void check_in_sync(const std::string& when);
  void restore(const std::string& path, data::BatchSource& source);

  models::CecPolicy policy_;
  TrainerOptions options_;
  torch::Device device_;
  std::unique_ptr<torch::optim::AdamW> optimizer_;
  std::function<data::Batch(int64_t)> validation_;
  core::Rng rng_;
  bool tensorboard_ = true;
  // The loop's state during run(): its source, the step's statistics, the latest validation loss
  // (shown in the progress bar) and whether this step validated (its row then holds the loss).
  data::BatchSource* run_source_ = nullptr;
  const data::BatchSource* save_source_ = nullptr;
  std::function<void(const StepStats&)> after_step_;
  StepStats last_;
  double val_loss_ = 0;
  bool validated_ = false;
  std::shared_ptr<dist::Group> group_;
  std::unique_ptr<dist::GradientSync> sync_;
};

}  // namespace cec::train
