// IMPALA CNN with VPT's fan-in initialisation: each output unit's weights are rescaled to a fixed
// norm (1 for the stack convs, sqrt(sqrt(stacks)/blocks) inside residual blocks, 1.4 for dense).
#include "models/impala_cnn.h"

#include <cmath>

#include "cec/core/error.h"
#include "models/fan_in_init.h"
#include "models/image_ops.h"
#include "models/script_writer.h"

namespace cec::models {

namespace {
torch::nn::Conv2d conv3x3(int64_t in, int64_t out) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 3).padding(1));
}
}  // namespace

ImpalaCnnImpl::ImpalaCnnImpl(const ImpalaCnnOptions& options) : options_(options) {
  check(options_.in_shape().size() == 3, "ImpalaCnn: in_shape must be [C, H, W]");
  check(!options_.channels().empty() && options_.blocks() >= 0 && options_.out_dim() >= 1,
        "ImpalaCnn: needs at least one stack, blocks >= 0 and out_dim >= 1");
  const double n_stacks = static_cast<double>(options_.channels().size());
  const double block_scale = std::sqrt(std::sqrt(n_stacks) / std::sqrt(std::max<int64_t>(1, options_.blocks())));
  int64_t in = options_.in_shape()[0];
  for (size_t s = 0; s < options_.channels().size(); ++s) {
    const int64_t out = options_.channels()[s];
    const std::string name = "stack" + std::to_string(s);
    Stack st;
    st.first = register_module(name + "_conv", conv3x3(in, out));
    fan_in_init(st.first, 1.0);
    for (int64_t b = 0; b < options_.blocks(); ++b) {
      const std::string bn = name + "_block" + std::to_string(b);
      auto c0 = register_module(bn + "_conv0", conv3x3(out, out));
      auto c1 = register_module(bn + "_conv1", conv3x3(out, out));
      fan_in_init(c0, block_scale);
      fan_in_init(c1, block_scale);
      st.blocks.emplace_back(c0, c1);
    }
    stacks_.push_back(std::move(st));
    in = out;
  }
  const auto ts = trunk_shape();
  dense_ = register_module("dense", torch::nn::Linear(ts[0] * ts[1] * ts[2], options_.out_dim()));
  fan_in_init(dense_, 1.4);
}

std::vector<int64_t> ImpalaCnnImpl::trunk_shape() const {
  int64_t h = options_.in_shape()[1], w = options_.in_shape()[2];
  for (size_t s = 0; s < options_.channels().size(); ++s) {
    h = (h + 1) / 2;
    w = (w + 1) / 2;
  }
  return {options_.channels().back(), h, w};
}

torch::Tensor ImpalaCnnImpl::forward(const torch::Tensor& x) {
  const auto& in = options_.in_shape();
  const bool seq = x.dim() == 5;
  if (!(seq || x.dim() == 4) || x.size(-3) != in[0] || x.size(-2) != in[1] || x.size(-1) != in[2])
    fail_input("ImpalaCnn", "image", "[B, T, " + std::to_string(in[0]) + ", " + std::to_string(in[1]) + ", " +
                                         std::to_string(in[2]) + "] or [N, C, H, W]",
               c10::str(x.sizes()));
  auto h = to_unit_float(x.reshape({-1, in[0], in[1], in[2]}));
  for (auto& st : stacks_) {
    h = torch::relu(st.first->forward(h));
    h = torch::max_pool2d(h, 3, 2, 1);
    for (auto& [c0, c1] : st.blocks) h = h + torch::relu(c1->forward(torch::relu(c0->forward(h))));
  }
  auto y = torch::relu(dense_->forward(h.flatten(1)));
  if (seq) return y.view({x.size(0), x.size(1), options_.out_dim()});
  return y;
}

void impala_cnn_script(script::Writer& W, const ImpalaCnnOptions& options, const std::string& path, bool uint8) {
  using script::conv;
  W.line(1, "h = " + to_unit_float_script("x", uint8));
  for (size_t s = 0; s < options.channels().size(); ++s) {
    const std::string sp = path + ".stack" + std::to_string(s);
    W.line(1, "h = torch.relu(" + conv(W, "h", sp + "_conv", 1, 1) + ")");
    W.line(1, "h = torch.max_pool2d(h, [3, 3], [2, 2], [1, 1], [1, 1], False)");
    for (int64_t b = 0; b < options.blocks(); ++b) {
      const std::string bp = sp + "_block" + std::to_string(b);
      W.line(1, "h = h + torch.relu(" + conv(W, "torch.relu(" + conv(W, "h", bp + "_conv0", 1, 1) + ")", bp + "_conv1", 1, 1) +
                    ")");
    }
  }
  W.line(1, "return torch.relu(" + script::linear(W, "torch.flatten(h, 1)", path + ".dense") + ")");
}

}  // namespace cec::models
