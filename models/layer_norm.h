// Layer normalisation whose gradients do not depend on the thread count.
#pragma once
#include <torch/torch.h>

namespace cec::models {

// ln(x) with the same forward values as torch::nn::LayerNorm (at::native_layer_norm, bitwise), and
// a backward whose result is the same for any number of threads: the input's gradient row by row
// (at::native_layer_norm_backward without the parameters), the weight's and the bias's as sums over
// the rows of grad * x_hat and grad. LibTorch 1.13's fused CPU backward accumulates the parameter
// gradients in one partial sum per thread, so a training step, and every step after it, rounded
// differently with 1 and 2 threads (tests/train/test_trainer.cpp, "[determinism]").
torch::Tensor deterministic_layer_norm(const torch::nn::LayerNorm& ln, const torch::Tensor& x);

}  // namespace cec::models
