// LibTorch default CPU generator state.
#include "cec/train/torch_rng.h"

#include <ATen/CPUGeneratorImpl.h>

#include <mutex>

#include "models/seeded_init.h"

namespace cec::train {

// Under seeded_init's mutex as well: a run resuming on one thread (which restores the generator)
// must not re-seed it in the middle of another thread's seeded parameter initialisation.

torch::Tensor torch_rng_state() {
  const std::lock_guard<std::mutex> init(models::torch_init_mutex());
  auto gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  return gen.get_state();
}

void set_torch_rng_state(const torch::Tensor& state) {
  const std::lock_guard<std::mutex> init(models::torch_init_mutex());
  auto gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  gen.set_state(state);
}

}  // namespace cec::train
