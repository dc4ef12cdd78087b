// The learning-rate schedule: linear warm-up, then a cosine decay to a floor. A pure function of
// the step, so a resumed run recomputes exactly the rates of an uninterrupted one.
#pragma once
#include <cstdint>

#include "cec/train/trainer_options.h"

namespace cec::train {

// Rate for optimiser step `step` (0-based):
//   step < W:       warmup_from + (lr - warmup_from) * step / W
//   W <= step < T:  min_lr + (lr - min_lr) * (1 + cos(pi * (step - W) / (T - W))) / 2
//   step >= T:      min_lr
// with W = warmup_steps and T = total_steps.
double learning_rate(const TrainerOptions& o, int64_t step);

}  // namespace cec::train
