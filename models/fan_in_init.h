// The release's (VPT lineage) fan-in initialisation: every output row of a weight (all input
// dimensions of a conv filter) is rescaled to a fixed L2 norm and the bias, if any, is zeroed.
#pragma once
#include <torch/torch.h>

namespace cec::models {

// weight [O, ...] rows rescaled to L2 norm `row_norm`; bias (may be undefined) set to zero.
inline void fan_in_init_(torch::Tensor& weight, torch::Tensor& bias, double row_norm) {
  torch::NoGradGuard no_grad;
  std::vector<int64_t> dims;
  for (int64_t d = 1; d < weight.dim(); ++d) dims.push_back(d);
  weight.mul_(row_norm / weight.norm(2, dims, /*keepdim=*/true));
  if (bias.defined()) bias.zero_();
}

// For torch::nn::Linear / Conv2d holders.
template <class M>
void fan_in_init(M& layer, double row_norm) {
  fan_in_init_(layer->weight, layer->bias, row_norm);
}

}  // namespace cec::models
