// LibTorch default CPU generator state.
#include "cec/train/torch_rng.h"

#include <ATen/CPUGeneratorImpl.h>

#include <mutex>

namespace cec::train {

torch::Tensor torch_rng_state() {
  auto gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  return gen.get_state();
}

void set_torch_rng_state(const torch::Tensor& state) {
  auto gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  gen.set_state(state);
}

}  // namespace cec::train
