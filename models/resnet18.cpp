// ResNet-18 trunk: 7x7/2 stem + 3x3/2 max-pool, four stages of two basic blocks (64..512
// channels, stride 2 from the second stage on); Kaiming fan-out init, norms start at identity.
#include "models/resnet18.h"

#include "cec/core/error.h"

namespace cec::models {

namespace {
torch::nn::Conv2d conv(int64_t in, int64_t out, int64_t k, int64_t stride, int64_t pad) {
  auto c = torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, k).stride(stride).padding(pad).bias(false));
  torch::nn::init::kaiming_normal_(c->weight, 0.0, torch::kFanOut, torch::kReLU);
  return c;
}
}  // namespace

torch::nn::AnyModule ResNet18Impl::make_norm(const std::string& name, int64_t channels) {
  if (options_.norm() == "batch")
    return torch::nn::AnyModule(register_module(name, torch::nn::BatchNorm2d(channels)));
  return torch::nn::AnyModule(
      register_module(name, torch::nn::GroupNorm(torch::nn::GroupNormOptions(channels / 16, channels))));
}

ResNet18Impl::ResNet18Impl(const ResNet18Options& options) : options_(options) {
  if (options_.norm() != "batch" && options_.norm() != "group")
    fail_input("ResNet18Options", "norm", "\"batch\" or \"group\"", "\"" + options_.norm() + "\"");
  stem_ = register_module("conv1", conv(options_.in_channels(), 64, 7, 2, 3));
  stem_norm_ = make_norm("bn1", 64);
  const int64_t widths[4] = {64, 128, 256, 512};
  int64_t in = 64;
  for (int stage = 0; stage < 4; ++stage) {
    for (int j = 0; j < 2; ++j) {
      const int64_t out = widths[stage];
      const int64_t stride = (stage > 0 && j == 0) ? 2 : 1;
      const std::string p = "layer" + std::to_string(stage + 1) + "_" + std::to_string(j) + "_";
      Block b;
      b.conv1 = register_module(p + "conv1", conv(in, out, 3, stride, 1));
      b.norm1 = make_norm(p + "bn1", out);
      b.conv2 = register_module(p + "conv2", conv(out, out, 3, 1, 1));
      b.norm2 = make_norm(p + "bn2", out);
      if (stride != 1 || in != out) {
        b.down = register_module(p + "downsample", conv(in, out, 1, stride, 0));
        b.down_norm = make_norm(p + "downsample_bn", out);
      }
      blocks_.push_back(std::move(b));
      in = out;
    }
  }
}

int64_t ResNet18Impl::out_side(int64_t side) {
  side = (side + 2 * 3 - 7) / 2 + 1;  // stem conv
  side = (side + 2 - 3) / 2 + 1;      // max-pool
  for (int stage = 1; stage < 4; ++stage) side = (side + 2 - 3) / 2 + 1;
  return side;
}

torch::Tensor ResNet18Impl::run_block(Block& b, const torch::Tensor& x) {
  auto h = torch::relu(b.norm1.forward(b.conv1->forward(x)));
  h = b.norm2.forward(b.conv2->forward(h));
  const auto skip = b.down.is_empty() ? x : b.down_norm.forward(b.down->forward(x));
  return torch::relu(h + skip);
}

torch::Tensor ResNet18Impl::forward(const torch::Tensor& x_nchw) {
  auto h = torch::relu(stem_norm_.forward(stem_->forward(x_nchw)));
  h = torch::max_pool2d(h, 3, 2, 1);
  for (auto& b : blocks_) h = run_block(b, h);
  return h;
}

}  // namespace cec::models
