// Symbolic-view encoder: same-padding convs keep the S x S grid, so the dense layer sees every cell.
#include "models/symbolic_encoder.h"

#include "cec/core/error.h"
#include "models/script_writer.h"

namespace cec::models {

PlaneNorm symbolic_plane_norm(PlaneView view, int64_t planes) {
  if (view == PlaneView::kRaw) return {std::vector<double>(planes, 0.0), std::vector<double>(planes, 1.0)};
  if (planes != 4)
    fail_input("SymbolicEncoderOptions", "symbolic.view",
               "a 4-plane observation for view 'maze' (solid, region, goal, level; or view: raw)",
               std::to_string(planes) + " planes");
  // Region ids are 1 + region index (0 = none) and rarely exceed 2 x rooms; levels are stored as
  // 128 + (cell level - agent level) and differ by a few levels at most.
  return {{0.0, 0.0, 0.0, 128.0}, {1.0, 1.0 / 16.0, 1.0, 0.25}};
}

SymbolicEncoderImpl::SymbolicEncoderImpl(const SymbolicEncoderOptions& options) : options_(options) {
  check(options_.in_shape().size() == 3, "SymbolicEncoder: in_shape must be [C, H, W]");
  check(!options_.channels().empty() && options_.out_dim() >= 1, "SymbolicEncoder: needs channels and out_dim >= 1");
  const PlaneNorm norm = symbolic_plane_norm(options_.view(), options_.in_shape()[0]);
  offset_c11_ = torch::tensor(norm.offset, torch::kFloat32).view({-1, 1, 1});
  scale_c11_ = torch::tensor(norm.scale, torch::kFloat32).view({-1, 1, 1});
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
  auto h = normalise(x.reshape({-1, s[0], s[1], s[2]}));
  for (auto& c : convs_) h = torch::relu(c->forward(h));
  auto y = torch::relu(dense_->forward(h.flatten(1)));
  if (seq) return y.view({x.size(0), x.size(1), options_.out_dim()});
  return y;
}

torch::Tensor SymbolicEncoderImpl::normalise(const torch::Tensor& x_nchw) const {
  const auto h = x_nchw.to(torch::kFloat32);
  return (h - offset_c11_.to(h.device())) * scale_c11_.to(h.device());
}

void symbolic_encoder_script(script::Writer& W, const SymbolicEncoderOptions& options, const std::string& path) {
  using script::code;
  using script::kFloat32;
  using script::num;
  W.line(1, "h = x.to(" + code(kFloat32) + ")");
  // normalise(): (x - offset) * scale per plane.
  const auto pn = symbolic_plane_norm(options.view(), options.in_shape()[0]);
  std::string off = "[", sc = "[";
  for (size_t c = 0; c < pn.offset.size(); ++c) {
    off += (c ? ", " : "") + num(pn.offset[c]);
    sc += (c ? ", " : "") + num(pn.scale[c]);
  }
  W.line(1, "h = (h - torch.tensor(" + off + "], dtype=" + code(kFloat32) +
                ", device=h.device).view([-1, 1, 1])) * torch.tensor(" + sc + "], dtype=" + code(kFloat32) +
                ", device=h.device).view([-1, 1, 1])");
  for (size_t i = 0; i < options.channels().size(); ++i)
    W.line(1, "h = torch.relu(" + script::conv(W, "h", path + ".conv" + std::to_string(i), 1, 1) + ")");
  W.line(1, "return torch.relu(" + script::linear(W, "torch.flatten(h, 1)", path + ".dense") + ")");
}

}  // namespace cec::models
