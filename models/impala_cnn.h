// IMPALA-style image encoder of the maze policies (paper appendix; VPT / release layout): per stack
// conv3x3 + ReLU, max-pool 3 stride 2, residual block(s); then flatten, dense 256 + ReLU.
#pragma once
#include <torch/torch.h>

#include <string>
#include <vector>

namespace cec::models {

namespace script {
class Writer;
}  // namespace script

struct ImpalaCnnOptions {
  // Input image, CHW. Taken from the policy's observation spec, so not a config key.
  TORCH_ARG(std::vector<int64_t>, in_shape) = std::vector<int64_t>{3, 72, 96};
  TORCH_ARG(std::vector<int64_t>, channels) = std::vector<int64_t>{16, 32, 32};
  TORCH_ARG(int64_t, blocks) = 1;  // residual blocks per stack ("Number of ConvNet Blocks")
  TORCH_ARG(int64_t, out_dim) = 256;

 public:
  template <class V>
  void fields(V& v) {
    v("channels", channels_);
    v("blocks", blocks_);
    v("out_dim", out_dim_);
  }
};

class ImpalaCnnImpl : public torch::nn::Module {
 public:
  explicit ImpalaCnnImpl(const ImpalaCnnOptions& options = {});

  // x [B, T, C, H, W] (uint8 scaled by 1/255, or float in [0, 1]) -> [B, T, out_dim].
  // Also accepts [N, C, H, W] -> [N, out_dim].
  torch::Tensor forward(const torch::Tensor& x);

  // [C, H, W] after the last stack (each max-pool halves H and W, rounding up).
  std::vector<int64_t> trunk_shape() const;
  const ImpalaCnnOptions& options() const { return options_; }

 private:
  struct Stack {
    torch::nn::Conv2d first{nullptr};
    std::vector<std::pair<torch::nn::Conv2d, torch::nn::Conv2d>> blocks;
  };
  ImpalaCnnOptions options_;
  std::vector<Stack> stacks_;
  torch::nn::Linear dense_{nullptr};
};
TORCH_MODULE(ImpalaCnn);

// TorchScript twin of ImpalaCnnImpl::forward (cec/export): the body (indent 1) of a method whose
// argument `x` is [N, C, H, W] (uint8 if `uint8`, else float), returning [N, out_dim]; the
// module's weights at `path`.
void impala_cnn_script(script::Writer& W, const ImpalaCnnOptions& options, const std::string& path, bool uint8);

}  // namespace cec::models
