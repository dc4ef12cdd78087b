// Camera encoder: crop -> ResNet-18 -> spatial softmax -> linear, on B*T images at once.
#include "models/resnet_spatial_softmax.h"

#include "cec/core/error.h"
#include "models/image_ops.h"
#include "models/script_writer.h"

namespace cec::models {

ResNetSpatialSoftmaxImpl::ResNetSpatialSoftmaxImpl(const ResNetSpatialSoftmaxOptions& options) : options_(options) {
  check(options_.in_shape().size() == 3, "ResNetSpatialSoftmax: in_shape must be [C, H, W]");
  const bool crops = options_.crop_height() > 0 || options_.crop_width() > 0;
  if (crops && (options_.crop_height() > options_.in_shape()[1] || options_.crop_width() > options_.in_shape()[2] ||
                options_.crop_height() < 1 || options_.crop_width() < 1))
    fail_input("ResNetSpatialSoftmaxOptions", "crop_height/crop_width",
               "a crop inside the " + std::to_string(options_.in_shape()[1]) + "x" +
                   std::to_string(options_.in_shape()[2]) + " image",
               std::to_string(options_.crop_height()) + "x" + std::to_string(options_.crop_width()));
  auto resnet = options_.resnet();
  resnet.in_channels(options_.in_shape()[0]);
  trunk_ = register_module("resnet", ResNet18(resnet));
  auto ss = options_.spatial_softmax();
  ss.in_channels(ResNet18Impl::kOutChannels);
  pool_ = register_module("spatial_softmax", SpatialSoftmax(ss));
  if (options_.feature_dim() > 0)
    proj_ = register_module("proj", torch::nn::Linear(2 * pool_->num_keypoints(), options_.feature_dim()));
}

int64_t ResNetSpatialSoftmaxImpl::out_dim() const {
  return options_.feature_dim() > 0 ? options_.feature_dim() : 2 * pool_->num_keypoints();
}

torch::Tensor ResNetSpatialSoftmaxImpl::crop(const torch::Tensor& x_nchw, core::Rng* rng) {
  if (options_.crop_height() <= 0 && options_.crop_width() <= 0) return x_nchw;
  if (!is_training()) return center_crop(x_nchw, options_.crop_height(), options_.crop_width());
  check(rng != nullptr, "ResNetSpatialSoftmax: random crops in training mode need a generator (rng is null)");
  return random_crop(x_nchw, options_.crop_height(), options_.crop_width(), *rng);
}

torch::Tensor ResNetSpatialSoftmaxImpl::forward(const torch::Tensor& x, core::Rng* rng) {
  const auto& s = options_.in_shape();
  const bool seq = x.dim() == 5;
  if (!(seq || x.dim() == 4) || x.size(-3) != s[0] || x.size(-2) != s[1] || x.size(-1) != s[2])
    fail_input("ResNetSpatialSoftmax", "image",
               "[B, T, " + std::to_string(s[0]) + ", " + std::to_string(s[1]) + ", " + std::to_string(s[2]) +
                   "] or [N, C, H, W]",
               c10::str(x.sizes()));
  // Crop before the float conversion: fewer bytes to convert.
  const auto img = to_unit_float(crop(x.reshape({-1, s[0], s[1], s[2]}), rng));
  auto y = pool_->forward(trunk_->forward(img));
  if (proj_) y = proj_->forward(y);
  if (seq) return y.view({x.size(0), x.size(1), y.size(-1)});
  return y;
}

void resnet_spatial_softmax_script(script::Writer& W, const ResNetSpatialSoftmaxOptions& options,
                                   const std::string& path, bool uint8) {
  const auto& s = options.in_shape();
  if (options.crop_height() > 0 || options.crop_width() > 0)
    center_crop_script(W, 1, "x", s[1], s[2], options.crop_height(), options.crop_width());
  W.line(1, "h = " + to_unit_float_script("x", uint8));
  resnet18_script(W, options.resnet(), path + ".resnet");
  spatial_softmax_script(W, options.spatial_softmax(), path + ".spatial_softmax");
  if (options.feature_dim() > 0) W.line(1, "f = " + script::linear(W, "f", path + ".proj"));
  W.line(1, "return f");
}

}  // namespace cec::models
