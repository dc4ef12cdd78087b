// The compute devices a config may name: what this build runs. The framework's kernels (the band
// attention of the Transformer-XL, the step kernels, the PPO recurrence) are CPU code that reads
// and writes host memory, so "cpu" is the only device accepted; "cuda" and the like are refused
// naming the key, with why (no CUDA in this LibTorch build, or CPU-only kernels where it has it).
#pragma once
#include <string>

namespace cec::core {

// Throws cec::InputError(where, key, ...) unless `device` is a device this build runs ("cpu").
void require_runnable_device(const std::string& device, const std::string& where, const std::string& key);

}  // namespace cec::core
