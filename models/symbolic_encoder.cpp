// Symbolic-view encoder: same-padding convs keep the S x S grid, so the dense layer sees every cell.
#include "models/symbolic_encoder.h"

#include "cec/core/error.h"

namespace cec::models {

SymbolicEncoderImpl::SymbolicEncoderImpl(const SymbolicEncoderOptions& options) : options_(options) {
  check(options_.in_shape().size() == 3, "SymbolicEncoder: in_shape must be [C, H, W]");
  check(!options_.channels().empty() && options_.out_dim() >= 1, "SymbolicEncoder: needs channels and out_dim >= 1");
  int64_t in = options_.in_shape()[0];
  for (size_t i = 0; i < options_.channels().size(); ++i) {
    const int64_t out = options_.channels()[i];
    convs_.push_back(register_module("conv" + std::to_string(i),
                                     torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 3).padding(1))));
    in = out;
  }
  dense_ = register_module("dense",
                           torch::nn::Linear(in * options_.in_shape()[1] * options_.in_shape()[2], options_.out_dim()));
}

torch::Tensor SymbolicEncoderImpl::forward(const torch::Tensor& x) {
  const auto& s = options_.in_shape();
  const bool seq = x.dim() == 5;
  if (!(seq || x.dim() == 4) || x.size(-3) != s[0] || x.size(-2) != s[1] || x.size(-1) != s[2])
    fail_input("SymbolicEncoder", "symbolic view",
               "[B, T, " + std::to_string(s[0]) + ", " + std::to_string(s[1]) + ", " + std::to_string(s[2]) +
                   "] or [N, C, H, W]",
               c10::str(x.sizes()));
  auto h = x.reshape({-1, s[0], s[1], s[2]}).to(torch::kFloat32);
  if (options_.input_scale() != 1.0) h = h * options_.input_scale();
  for (auto& c : convs_) h = torch::relu(c->forward(h));
  auto y = torch::relu(dense_->forward(h.flatten(1)));
  if (seq) return y.view({x.size(0), x.size(1), options_.out_dim()});
  return y;
}

}  // namespace cec::models
