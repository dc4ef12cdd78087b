// Spatial softmax (Finn et al. 2016; robomimic's convention): a 1x1 conv to K keypoint maps, a
// softmax over each map's H x W cells, and the expected (x, y) of each map in [-1, 1].
#pragma once
#include <torch/torch.h>

#include <string>

namespace cec::models {

namespace script {
class Writer;
}  // namespace script

struct SpatialSoftmaxOptions {
  SpatialSoftmaxOptions(int64_t in_channels = 512) : in_channels_(in_channels) {}
  TORCH_ARG(int64_t, in_channels);
  TORCH_ARG(int64_t, keypoints) = 32;  // 0: no 1x1 conv, one keypoint per input channel
  TORCH_ARG(double, temperature) = 1.0;
  // robomimic's default keeps the temperature fixed (a buffer); true makes it a parameter.
  TORCH_ARG(bool, learnable_temperature) = false;

 public:
  template <class V>
  void fields(V& v) {
    v("keypoints", keypoints_);
    v("temperature", temperature_);
    v("learnable_temperature", learnable_temperature_);
  }
};

class SpatialSoftmaxImpl : public torch::nn::Module {
 public:
  explicit SpatialSoftmaxImpl(const SpatialSoftmaxOptions& options = {});

  // f_nchw [N, C, H, W] -> [N, K, 2] holding (x, y) per keypoint: x runs over the width from -1
  // (column 0) to +1 (column W - 1), y over the height from -1 (row 0) to +1 (row H - 1).
  torch::Tensor keypoints(const torch::Tensor& f_nchw);
  // keypoints flattened to [N, 2K] as (x0, y0, x1, y1, ...).
  torch::Tensor forward(const torch::Tensor& f_nchw);

  int64_t num_keypoints() const;
  torch::nn::Conv2d conv() const { return conv_; }
  const SpatialSoftmaxOptions& options() const { return options_; }

 private:
  SpatialSoftmaxOptions options_;
  torch::nn::Conv2d conv_{nullptr};
  torch::Tensor temperature_;
};
TORCH_MODULE(SpatialSoftmax);

// TorchScript twin of SpatialSoftmaxImpl::forward (cec/export): lines (indent 1) that read the
// float [N, C, H, W] variable `h` and define `f` [N, 2K]; the module's weights at `path`.
void spatial_softmax_script(script::Writer& W, const SpatialSoftmaxOptions& options, const std::string& path);

}  // namespace cec::models
