// ResNet-18 convolutional trunk (He et al. 2015; torchvision layout conv1 .. layer4, no average
// pool or classifier), randomly initialised: the camera backbone of robomimic and the paper.
#pragma once
#include <torch/torch.h>

#include <string>
#include <vector>

namespace cec::models {

namespace script {
class Writer;
}  // namespace script

struct ResNet18Options {
  TORCH_ARG(int64_t, in_channels) = 3;
  // "batch" (torchvision, robomimic, the paper) or "group" (GroupNorm, 16 channels per group:
  // each image is normalised on its own, so outputs do not depend on the rest of the batch).
  TORCH_ARG(std::string, norm) = "batch";

 public:
  template <class V>
  void fields(V& v) {
    v("norm", norm_);
  }
};

class ResNet18Impl : public torch::nn::Module {
 public:
  explicit ResNet18Impl(const ResNet18Options& options = {});

  // x_nchw [N, C, H, W] float -> [N, 512, ceil(H/32), ceil(W/32)] (76x76 -> 3x3).
  torch::Tensor forward(const torch::Tensor& x_nchw);

  static constexpr int64_t kOutChannels = 512;
  // Channels of the four stages (two basic blocks each, stride 2 from the second stage on).
  static constexpr int64_t kStageWidths[4] = {64, 128, 256, kOutChannels};
  // Groups of the "group" norm over `channels`: 16 channels per group.
  static int64_t norm_groups(int64_t channels) { return channels / 16; }
  // Spatial size of the output for an input side `side`.
  static int64_t out_side(int64_t side);
  const ResNet18Options& options() const { return options_; }

 private:
  struct Block {
    torch::nn::Conv2d conv1{nullptr}, conv2{nullptr}, down{nullptr};
    torch::nn::AnyModule norm1, norm2, down_norm;
  };
  torch::nn::AnyModule make_norm(const std::string& name, int64_t channels);
  torch::Tensor run_block(Block& b, const torch::Tensor& x);

  ResNet18Options options_;
  torch::nn::Conv2d stem_{nullptr};
  torch::nn::AnyModule stem_norm_;
  std::vector<Block> blocks_;
};
TORCH_MODULE(ResNet18);

// TorchScript twins (cec/export), in eval mode (BatchNorm running statistics): the expression of
// the norm layer of kind `norm` ("batch" or "group") at `path` over `channels` applied to x, and
// ResNet18Impl::forward as lines (indent 1) that replace the float [N, C, H, W] variable `h` by
// the trunk's output, the module's weights at `path`.
std::string resnet18_norm_script(const script::Writer& W, const std::string& x, const std::string& path,
                                 const std::string& norm, int64_t channels);
void resnet18_script(script::Writer& W, const ResNet18Options& options, const std::string& path);

}  // namespace cec::models
