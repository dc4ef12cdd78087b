// A plain ReLU multilayer perceptron with orthogonal initialisation, the building block of the
// action heads (the release's heads are such MLPs with a small-gain last layer).
#pragma once
#include <torch/torch.h>

#include <string>

namespace cec::models {

namespace script {
class Writer;
}  // namespace script

struct MlpOptions {
  MlpOptions(int64_t in_dim, int64_t hidden, int64_t out_dim, int64_t layers)
      : in_dim_(in_dim), hidden_(hidden), out_dim_(out_dim), layers_(layers) {}
  TORCH_ARG(int64_t, in_dim);
  TORCH_ARG(int64_t, hidden);
  TORCH_ARG(int64_t, out_dim);
  // Number of Linear layers (>= 1): layers - 1 hidden layers of width `hidden`, ReLU between.
  TORCH_ARG(int64_t, layers);
  // Orthogonal gain of the last layer; small values start the head near uniform / zero mean.
  TORCH_ARG(double, last_layer_gain) = 0.01;
};

// x_nd [..., in_dim] -> [..., out_dim]; no activation after the last layer.
class MlpImpl : public torch::nn::Module {
 public:
  explicit MlpImpl(const MlpOptions& options);
  torch::Tensor forward(const torch::Tensor& x);
  const MlpOptions& options() const { return options_; }

 private:
  MlpOptions options_;
  std::vector<torch::nn::Linear> linears_;
};
TORCH_MODULE(Mlp);

// TorchScript twin of MlpImpl::forward (cec/export): lines `out = ...` at `indent` that apply the
// Mlp at weight path `path` with `layers` Linear layers to the expression `in` (read once).
void mlp_script(script::Writer& W, int indent, const std::string& out, const std::string& in, const std::string& path,
                int64_t layers);

}  // namespace cec::models
