// Camera encoder of the manipulation policies (robomimic's VisualCore as the paper uses it): crop
// 84 -> 76 (random in training, centre at evaluation), ResNet-18 trunk, spatial softmax with 32
// keypoints, flatten to 64 and a linear projection to feature_dim.
#pragma once
#include <torch/torch.h>

#include <string>
#include <vector>

#include "cec/core/rng.h"
#include "models/resnet18.h"
#include "models/spatial_softmax.h"

namespace cec::models {

namespace script {
class Writer;
}  // namespace script

struct ResNetSpatialSoftmaxOptions {
  // Input image, CHW. Taken from the policy's observation spec, so not a config key.
  TORCH_ARG(std::vector<int64_t>, in_shape) = std::vector<int64_t>{3, 84, 84};
  TORCH_ARG(int64_t, crop_height) = 76;  // 0: no crop
  TORCH_ARG(int64_t, crop_width) = 76;
  TORCH_ARG(ResNet18Options, resnet) = ResNet18Options{};
  TORCH_ARG(SpatialSoftmaxOptions, spatial_softmax) = SpatialSoftmaxOptions{ResNet18Impl::kOutChannels};
  // robomimic's VisualCore ends with Linear(2K, feature_dimension = 64); 0 leaves the 2K keypoint
  // coordinates unprojected.
  TORCH_ARG(int64_t, feature_dim) = 64;

 public:
  template <class V>
  void fields(V& v) {
    v("crop_height", crop_height_);
    v("crop_width", crop_width_);
    v("resnet", resnet_);
    v("spatial_softmax", spatial_softmax_);
    v("feature_dim", feature_dim_);
  }
};

class ResNetSpatialSoftmaxImpl : public torch::nn::Module {
 public:
  explicit ResNetSpatialSoftmaxImpl(const ResNetSpatialSoftmaxOptions& options = {});

  // x [B, T, 3, H, W] uint8 (or float in [0, 1]) -> [B, T, out_dim()]; also [N, 3, H, W] -> [N, out_dim()].
  // In training mode each image gets its own random crop drawn from rng, which is then required;
  // in eval mode the centre crop is used and rng is ignored.
  torch::Tensor forward(const torch::Tensor& x, core::Rng* rng = nullptr);

  // The crop alone (the training/eval switch above), x_nchw [N, C, H, W] of any dtype.
  torch::Tensor crop(const torch::Tensor& x_nchw, core::Rng* rng);

  int64_t out_dim() const;
  const ResNetSpatialSoftmaxOptions& options() const { return options_; }

 private:
  ResNetSpatialSoftmaxOptions options_;
  ResNet18 trunk_{nullptr};
  SpatialSoftmax pool_{nullptr};
  torch::nn::Linear proj_{nullptr};
};
TORCH_MODULE(ResNetSpatialSoftmax);

// TorchScript twin of ResNetSpatialSoftmaxImpl::forward in eval mode (centre crop, BatchNorm
// running statistics; cec/export): the body (indent 1) of a method whose argument `x` is
// [N, C, H, W] with CHW = in_shape (uint8 if `uint8`, else float), returning [N, out_dim()]; the
// module's weights at `path`.
void resnet_spatial_softmax_script(script::Writer& W, const ResNetSpatialSoftmaxOptions& options,
                                   const std::string& path, bool uint8);

}  // namespace cec::models
