// Encoder for the maze suite's cheap symbolic ego-centric view ([C, S, S] planes, docs/maze.md):
// per-plane normalisation to O(1) values, a small conv stack (3x3, stride 1, ReLU) then dense +
// ReLU; a fast stand-in for the IMPALA CNN.
#pragma once
#include <torch/torch.h>

#include <string>
#include <vector>

#include "cec/core/enum_names.h"

namespace cec::models {

namespace script {
class Writer;
}  // namespace script

// How the encoder scales the planes before the convs (SymbolicEncoderOptions::view).
enum class PlaneView { kMaze, kRaw };

struct SymbolicEncoderOptions {
  // Input planes, CHW. Taken from the policy's observation spec, so not a config key.
  TORCH_ARG(std::vector<int64_t>, in_shape) = std::vector<int64_t>{8, 9, 9};
  TORCH_ARG(std::vector<int64_t>, channels) = std::vector<int64_t>{32, 64};
  TORCH_ARG(int64_t, out_dim) = 256;
  // How the planes are scaled before the convs:
  //   maze (default): the maze suite's 4-plane view (envs/maze/renderer.h), each plane mapped to
  //     O(1): solid 0/1 as is, region id / 16, goal 0/1 as is, relative level (v - 128) / 4. Needs
  //     exactly 4 planes.
  //   raw: planes as stored, cast to float (for views that already hold O(1) values).
  TORCH_ARG(PlaneView, view) = PlaneView::kMaze;

 public:
  template <class V>
  void fields(V& v) {
    v("channels", channels_);
    v("out_dim", out_dim_);
    v("view", view_);
  }
};

// Per-plane (offset, scale) of a view: the encoder computes (x - offset) * scale. Throws
// cec::InputError naming `symbolic.view` for a plane count the view does not fit.
struct PlaneNorm {
  std::vector<double> offset, scale;
};
PlaneNorm symbolic_plane_norm(PlaneView view, int64_t planes);

class SymbolicEncoderImpl : public torch::nn::Module {
 public:
  explicit SymbolicEncoderImpl(const SymbolicEncoderOptions& options = {});

  // x [B, T, C, H, W] (uint8 or float) -> [B, T, out_dim]; also [N, C, H, W] -> [N, out_dim].
  torch::Tensor forward(const torch::Tensor& x);
  // The normalised float planes the convs see, [N, C, H, W] -> [N, C, H, W].
  torch::Tensor normalise(const torch::Tensor& x_nchw) const;

  const SymbolicEncoderOptions& options() const { return options_; }

 private:
  SymbolicEncoderOptions options_;
  torch::Tensor offset_c11_, scale_c11_;  // [C, 1, 1], constants of the view (not parameters)
  std::vector<torch::nn::Conv2d> convs_;
  torch::nn::Linear dense_{nullptr};
};
TORCH_MODULE(SymbolicEncoder);

// TorchScript twin of SymbolicEncoderImpl::forward (cec/export): the body (indent 1) of a method
// whose argument `x` is [N, C, H, W] with C = in_shape[0] planes (any dtype), returning
// [N, out_dim]; the module's weights at `path`.
void symbolic_encoder_script(script::Writer& W, const SymbolicEncoderOptions& options, const std::string& path);

}  // namespace cec::models

namespace cec::core {
template <>
struct EnumNames<models::PlaneView> {
  static std::vector<std::pair<models::PlaneView, const char*>> values() {
    return {{models::PlaneView::kMaze, "maze"}, {models::PlaneView::kRaw, "raw"}};
  }
};
}  // namespace cec::core
