// Warm-up + cosine learning-rate schedule.
#include "cec/train/schedule.h"

#include <cmath>

namespace cec::train {

double learning_rate(const TrainerOptions& o, int64_t step) {
  if (step < 0) step = 0;
  if (step < o.warmup_steps)
    return o.warmup_from + (o.lr - o.warmup_from) * static_cast<double>(step) / static_cast<double>(o.warmup_steps);
  if (step >= o.total_steps) return o.min_lr;
  const double progress =
      static_cast<double>(step - o.warmup_steps) / static_cast<double>(o.total_steps - o.warmup_steps);
  return o.min_lr + 0.5 * (o.lr - o.min_lr) * (1.0 + std::cos(M_PI * progress));
}

}  // namespace cec::train
