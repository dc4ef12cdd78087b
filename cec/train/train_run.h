// One training run as `cec train` performs it: the run folder (config.yaml, metrics.csv,
// checkpoints/), the batch source, the seeded policy, resume, and the training loop.
#pragma once
#include <string>

#include "cec/train/train_config.h"

namespace cec::train {

struct RunResult {
  std::string run_dir;
  int64_t start_step = 0;  // 0 for a fresh run, the checkpoint's step when resumed
  int64_t steps_done = 0;
};

// resolved_yaml is written as <run_dir>/config.yaml. Without `resume`, a run folder that already
// holds checkpoints is an error (nothing is overwritten); with it, training continues from the
// newest checkpoint (or starts fresh when there is none).
RunResult run_training(const TrainConfig& config, bool resume, const std::string& resolved_yaml,
                       const std::string& where);

}  // namespace cec::train
