// Devices a config may name (device.h).
#include "cec/core/device.h"

#include <torch/torch.h>

#include "cec/core/error.h"

namespace cec::core {

void require_runnable_device(const std::string& device, const std::string& where, const std::string& key) {
  torch::Device parsed(torch::kCPU);
  try {
    parsed = torch::Device(device);
  } catch (const std::exception&) {
    fail_input(where, key, "a torch device name (this build runs: cpu)", "'" + device + "'");
  }
  if (parsed.is_cpu()) return;
  const std::string why = torch::cuda::is_available()
                              ? "the framework's kernels (band attention, step kernels, the PPO recurrence) run on "
                                "the CPU only"
                              : "this LibTorch build has no CUDA (torch::cuda::is_available() is false)";
  fail_input(where, key, "cpu: " + why, "'" + device + "'");
}

}  // namespace cec::core
