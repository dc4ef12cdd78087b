// Encoder for the maze suite's cheap symbolic ego-centric view ([C, S, S] planes, docs/maze.md):
// a small conv stack (3x3, stride 1, ReLU) then dense + ReLU; a fast stand-in for the IMPALA CNN.
#pragma once
#include <torch/torch.h>

#include <vector>

namespace cec::models {

struct SymbolicEncoderOptions {
  // Input planes, CHW. Taken from the policy's observation spec, so not a config key.
  TORCH_ARG(std::vector<int64_t>, in_shape) = std::vector<int64_t>{8, 9, 9};
  TORCH_ARG(std::vector<int64_t>, channels) = std::vector<int64_t>{32, 64};
  TORCH_ARG(int64_t, out_dim) = 256;
  // Inputs are multiplied by this after conversion to float (1: planes hold 0/1 values).
  TORCH_ARG(double, input_scale) = 1.0;

 public:
  template <class V>
  void fields(V& v) {
    v("channels", channels_);
    v("out_dim", out_dim_);
    v("input_scale", input_scale_);
  }
};

class SymbolicEncoderImpl : public torch::nn::Module {
 public:
  explicit SymbolicEncoderImpl(const SymbolicEncoderOptions& options = {});

  // x [B, T, C, H, W] (uint8 or float) -> [B, T, out_dim]; also [N, C, H, W] -> [N, out_dim].
  torch::Tensor forward(const torch::Tensor& x);

  const SymbolicEncoderOptions& options() const { return options_; }

 private:
  SymbolicEncoderOptions options_;
  std::vector<torch::nn::Conv2d> convs_;
  torch::nn::Linear dense_{nullptr};
};
TORCH_MODULE(SymbolicEncoder);

}  // namespace cec::models
