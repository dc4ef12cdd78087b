// Trainer presets and range checks.
#include "cec/train/trainer_options.h"

#include <torch/torch.h>

#include "cec/core/device.h"
#include "cec/core/error.h"
#include "cec/train/checkpoint.h"

namespace cec::train {

TrainerOptions TrainerOptions::maze() { return TrainerOptions{}; }

TrainerOptions TrainerOptions::manip() {
  TrainerOptions o;
  o.lr = 1e-4;
  o.warmup_steps = 0;
  o.warmup_from = 1e-4;
  o.total_steps = 20000;
  o.min_lr = 1e-5;
  return o;
}

TrainerOptions TrainerOptions::preset(const std::string& name, const std::string& where) {
  if (name == "maze") return maze();
  if (name == "manip") return manip();
  fail_input(where, "preset", "one of: maze, manip", "'" + name + "'");
}

void validate(const TrainerOptions& o, const std::string& where) {
  auto num = [](double x) { return std::to_string(x); };
  if (!(o.lr > 0)) fail_input(where, "train.lr", "a number > 0", num(o.lr));
  if (!(o.weight_decay >= 0)) fail_input(where, "train.weight_decay", "a number >= 0", num(o.weight_decay));
  if (o.warmup_steps < 0) fail_input(where, "train.warmup_steps", "an integer >= 0", std::to_string(o.warmup_steps));
  if (!(o.warmup_from >= 0)) fail_input(where, "train.warmup_from", "a number >= 0", num(o.warmup_from));
  if (o.total_steps <= o.warmup_steps)
    fail_input(where, "train.total_steps", "an integer > train.warmup_steps (" + std::to_string(o.warmup_steps) + ")",
               std::to_string(o.total_steps));
  if (!(o.min_lr >= 0)) fail_input(where, "train.min_lr", "a number >= 0", num(o.min_lr));
  if (o.steps < 0) fail_input(where, "train.steps", "an integer >= 0 (0 = total_steps)", std::to_string(o.steps));
  if (o.log_every <= 0) fail_input(where, "train.log_every", "an integer > 0", std::to_string(o.log_every));
  if (o.checkpoint_every <= 0)
    fail_input(where, "train.checkpoint_every", "an integer > 0", std::to_string(o.checkpoint_every));
  if (o.validate_every < 0)
    fail_input(where, "train.validate_every", "an integer >= 0 (0 = never)", std::to_string(o.validate_every));
  if (o.validate_batches <= 0)
    fail_input(where, "train.validate_batches", "an integer > 0", std::to_string(o.validate_batches));
  check_keep_checkpoints(o.keep_checkpoints, where);
  if (o.dist.check_every < 0)
    fail_input(where, "train.dist.check_every", "an integer >= 0 (0 = at start and resume only)",
               std::to_string(o.dist.check_every));
  if (!(o.dist.bucket_mb > 0)) fail_input(where, "train.dist.bucket_mb", "a number > 0", num(o.dist.bucket_mb));
  core::require_runnable_device(o.device, where, "train.device");
}

}  // namespace cec::train
