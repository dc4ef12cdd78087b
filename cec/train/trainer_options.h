// Hyperparameters of the imitation trainer (optimiser, schedule, clipping, logging, checkpoints),
// with the paper's two presets: maze (RL column of the appendix table) and manipulation (IL column).
#pragma once
#include <cstdint>
#include <string>

namespace cec::train {

// Data-parallel replicas (docs/distributed.md): used only when the job has WORLD_SIZE > 1.
struct DistTrainOptions {
  // Parameter checksums compared over ranks every this many steps (0 = only at start and resume).
  int64_t check_every = 100;
  // Gradient all-reduce bucket size in MiB (each bucket is reduced as soon as backward fills it).
  double bucket_mb = 4;

  template <class V>
  void fields(V& v) {
    v("check_every", check_every);
    v("bucket_mb", bucket_mb);
  }
};

struct TrainerOptions {
  // AdamW (betas 0.9/0.999, eps 1e-8 as torch's defaults).
  double lr = 5e-4;
  double weight_decay = 0.0;
  // Linear warm-up from `warmup_from` to `lr` over `warmup_steps`, then a cosine from `lr` to
  // `min_lr` that ends at step `total_steps` (the horizon counts the warm-up, as the release does);
  // `min_lr` is held after the horizon.
  int64_t warmup_steps = 1000;
  double warmup_from = 1e-5;
  int64_t total_steps = 100000;
  double min_lr = 1e-5;
  // Maximum global L2 norm of the gradient; <= 0 disables clipping.
  double grad_clip = 0.5;
  // Optimiser steps of this run (one batch each); 0 means `total_steps`.
  int64_t steps = 0;
  int64_t log_every = 10;          // metrics.csv row every this many steps
  int64_t checkpoint_every = 1000;  // checkpoint every this many steps (and always at the end)
  int64_t keep_checkpoints = 0;     // keep only the newest N checkpoints; 0 keeps all
  int64_t seed = 0;
  // false = the ablation "w/o cross-episodic attention": every episode start inside a curricular
  // sequence acts as a `first` flag (memory wiped, previous action reset), so attention never
  // crosses an episode boundary.
  bool cross_episodic = true;
  // Validation loss (metrics.csv column val_loss) every this many steps and at the end, over the
  // first `validate_batches` batches of the held-out episodes (data.loader.holdout > 0); the
  // same batches every time, so the column is comparable along the run. 0 = never.
  int64_t validate_every = 50;
  int64_t validate_batches = 4;
  // torch device string ("cpu", "cuda:0"); batches are moved there chunk by chunk.
  std::string device = "cpu";
  DistTrainOptions dist;

  int64_t steps_to_train() const { return steps > 0 ? steps : total_steps; }

  static TrainerOptions maze();
  static TrainerOptions manip();
  // "maze" or "manip"; fails naming `where` for any other name.
  static TrainerOptions preset(const std::string& name, const std::string& where);

  template <class V>
  void fields(V& v) {
    v("lr", lr);
    v("weight_decay", weight_decay);
    v("warmup_steps", warmup_steps);
    v("warmup_from", warmup_from);
    v("total_steps", total_steps);
    v("min_lr", min_lr);
    v("grad_clip", grad_clip);
    v("steps", steps);
    v("log_every", log_every);
    v("checkpoint_every", checkpoint_every);
    v("keep_checkpoints", keep_checkpoints);
    v("seed", seed);
    v("cross_episodic", cross_episodic);
    v("validate_every", validate_every);
    v("validate_batches", validate_batches);
    v("device", device);
    v("dist", dist);
  }
};

// Checks ranges (lr > 0, horizon beyond the warm-up, ...); errors name `where` and the key.
void validate(const TrainerOptions& o, const std::string& where);

}  // namespace cec::train
