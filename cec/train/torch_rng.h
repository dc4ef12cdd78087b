// Saving and restoring LibTorch's default CPU generator, which parameter initialisation and any
// torch-side random augmentation draw from, so that a resumed run continues the same stream.
#pragma once
#include <torch/torch.h>

namespace cec::train {

torch::Tensor torch_rng_state();
void set_torch_rng_state(const torch::Tensor& state);

}  // namespace cec::train
