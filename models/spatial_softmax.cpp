// Spatial softmax: keypoint maps -> per-map softmax over cells -> expected normalised coordinates.
#include "models/spatial_softmax.h"

#include "cec/core/error.h"
#include "models/script_writer.h"

namespace cec::models {

SpatialSoftmaxImpl::SpatialSoftmaxImpl(const SpatialSoftmaxOptions& options) : options_(options) {
  check(options_.temperature() > 0, "SpatialSoftmax: temperature must be > 0");
  if (options_.keypoints() > 0)
    conv_ = register_module("conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(options_.in_channels(),
                                                                               options_.keypoints(), 1)));
  auto t = torch::full({1}, options_.temperature());
  temperature_ = options_.learnable_temperature() ? register_parameter("temperature", t)
                                                  : register_buffer("temperature", t);
}

int64_t SpatialSoftmaxImpl::num_keypoints() const {
  return options_.keypoints() > 0 ? options_.keypoints() : options_.in_channels();
}

torch::Tensor SpatialSoftmaxImpl::keypoints(const torch::Tensor& f_nchw) {
  check(f_nchw.dim() == 4 && f_nchw.size(1) == options_.in_channels(),
        "SpatialSoftmax: expected [N, " + std::to_string(options_.in_channels()) + ", H, W], got " +
            c10::str(f_nchw.sizes()));
  const auto maps = conv_ ? conv_->forward(f_nchw) : f_nchw;
  const int64_t n = maps.size(0), k = maps.size(1), h = maps.size(2), w = maps.size(3);
  const auto attn_nkhw = torch::softmax((maps / temperature_).reshape({n, k, h * w}), -1).view({n, k, h, w});
  const auto opts = attn_nkhw.options();
  const auto pos_x_w = torch::linspace(-1.0, 1.0, w, opts);
  const auto pos_y_h = torch::linspace(-1.0, 1.0, h, opts);
  const auto x_nk = (attn_nkhw.sum(2) * pos_x_w).sum(-1);  // marginal over rows, then E[x]
  const auto y_nk = (attn_nkhw.sum(3) * pos_y_h).sum(-1);
  return torch::stack({x_nk, y_nk}, -1);
}

torch::Tensor SpatialSoftmaxImpl::forward(const torch::Tensor& f_nchw) { return keypoints(f_nchw).flatten(1); }

void spatial_softmax_script(script::Writer& W, const SpatialSoftmaxOptions& options, const std::string& path) {
  const std::string f32 = script::code(script::kFloat32);
  if (options.keypoints() > 0) W.line(1, "h = " + script::conv(W, "h", path + ".conv", 1, 0));
  W.line(1, "n = h.size(0)");
  W.line(1, "kp = h.size(1)");
  W.line(1, "hh = h.size(2)");
  W.line(1, "ww = h.size(3)");
  W.line(1, "attn = torch.softmax((h / " + W.w(path + ".temperature") +
                ").reshape([n, kp, hh * ww]), -1).reshape([n, kp, hh, ww])");
  W.line(1, "pos_x = torch.linspace(-1.0, 1.0, ww, dtype=" + f32 + ", device=h.device)");
  W.line(1, "pos_y = torch.linspace(-1.0, 1.0, hh, dtype=" + f32 + ", device=h.device)");
  W.line(1, "kx = (attn.sum(2) * pos_x).sum(-1)");
  W.line(1, "ky = (attn.sum(3) * pos_y).sum(-1)");
  W.line(1, "f = torch.stack([kx, ky], -1).flatten(1)");
}

}  // namespace cec::models
