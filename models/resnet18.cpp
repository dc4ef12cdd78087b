// ResNet-18 trunk: 7x7/2 stem + 3x3/2 max-pool, four stages of two basic blocks (64..512
// channels, stride 2 from the second stage on); Kaiming fan-out init, norms start at identity.
#include "models/resnet18.h"

#include "cec/core/error.h"
#include "models/script_writer.h"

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
      register_module(name, torch::nn::GroupNorm(torch::nn::GroupNormOptions(norm_groups(channels), channels))));
}

ResNet18Impl::ResNet18Impl(const ResNet18Options& options) : options_(options) {
  if (options_.norm() != "batch" && options_.norm() != "group")
    fail_input("ResNet18Options", "norm", "\"batch\" or \"group\"", "\"" + options_.norm() + "\"");
  stem_ = register_module("conv1", conv(options_.in_channels(), 64, 7, 2, 3));
  stem_norm_ = make_norm("bn1", 64);
  int64_t in = 64;
  for (int stage = 0; stage < 4; ++stage) {
    for (int j = 0; j < 2; ++j) {
      const int64_t out = kStageWidths[stage];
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

std::string resnet18_norm_script(const script::Writer& W, const std::string& x, const std::string& path,
                                 const std::string& norm, int64_t channels) {
  if (norm == "batch")
    return "torch.batch_norm(" + x + ", " + W.w(path + ".weight") + ", " + W.w(path + ".bias") + ", " +
           W.w(path + ".running_mean") + ", " + W.w(path + ".running_var") + ", False, 0.1, 1e-05, False)";
  return "torch.group_norm(" + x + ", " + std::to_string(ResNet18Impl::norm_groups(channels)) + ", " +
         W.w(path + ".weight") + ", " + W.w(path + ".bias") + ", 1e-05, False)";
}

void resnet18_script(script::Writer& W, const ResNet18Options& options, const std::string& path) {
  using script::conv;
  const std::string& nk = options.norm();
  auto norm = [&](const std::string& x, const std::string& p, int64_t channels) {
    return resnet18_norm_script(W, x, p, nk, channels);
  };
  W.line(1, "h = torch.relu(" + norm(conv(W, "h", path + ".conv1", 2, 3), path + ".bn1", 64) + ")");
  W.line(1, "h = torch.max_pool2d(h, [3, 3], [2, 2], [1, 1], [1, 1], False)");
  for (int stage = 0; stage < 4; ++stage) {
    for (int j = 0; j < 2; ++j) {
      const int64_t out = ResNet18Impl::kStageWidths[stage];
      const int64_t stride = (stage > 0 && j == 0) ? 2 : 1;
      const std::string bp = path + ".layer" + std::to_string(stage + 1) + "_" + std::to_string(j) + "_";
      W.line(1, "g = torch.relu(" + norm(conv(W, "h", bp + "conv1", stride, 1), bp + "bn1", out) + ")");
      W.line(1, "g = " + norm(conv(W, "g", bp + "conv2", 1, 1), bp + "bn2", out));
      if (W.has(bp + "downsample.weight"))
        W.line(1, "h = torch.relu(g + " + norm(conv(W, "h", bp + "downsample", stride, 0), bp + "downsample_bn", out) + ")");
      else
        W.line(1, "h = torch.relu(g + h)");
    }
  }
}

}  // namespace cec::models
