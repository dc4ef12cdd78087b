// Building a module from a seed: LibTorch's parameter initialisers draw from its process-wide
// default generator, so modules built on several threads at once (the quickstart's source agents
// and imitation runs side by side) take turns on it; otherwise their initial weights would depend
// on the interleaving. The generator is seeded right before `make` runs.
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <mutex>

namespace cec::models {

inline std::mutex& torch_init_mutex() {
  static std::mutex m;
  return m;
}

template <class Make>
auto seeded_init(uint64_t seed, Make&& make) {
  const std::lock_guard<std::mutex> lock(torch_init_mutex());
  torch::manual_seed(seed);
  return make();
}

}  // namespace cec::models
