// ReLU MLP with orthogonal initialisation (gain sqrt(2) for hidden layers, a small gain last).
#include "models/mlp.h"

#include <cmath>

#include "cec/core/error.h"
#include "models/script_writer.h"

namespace cec::models {

MlpImpl::MlpImpl(const MlpOptions& options) : options_(options) {
  check(options_.layers() >= 1, "Mlp: layers must be >= 1, got " + std::to_string(options_.layers()));
  int64_t in = options_.in_dim();
  for (int64_t i = 0; i < options_.layers(); ++i) {
    const bool last = i + 1 == options_.layers();
    const int64_t out = last ? options_.out_dim() : options_.hidden();
    auto linear = register_module("linear" + std::to_string(i), torch::nn::Linear(in, out));
    torch::NoGradGuard no_grad;
    torch::nn::init::orthogonal_(linear->weight, last ? options_.last_layer_gain() : std::sqrt(2.0));
    linear->bias.zero_();
    linears_.push_back(linear);
    in = out;
  }
}

torch::Tensor MlpImpl::forward(const torch::Tensor& x) {
  torch::Tensor h = x;
  for (size_t i = 0; i < linears_.size(); ++i) {
    h = linears_[i]->forward(h);
    if (i + 1 < linears_.size()) h = torch::relu(h);
  }
  return h;
}

void mlp_script(script::Writer& W, int indent, const std::string& out, const std::string& in, const std::string& path,
                int64_t layers) {
  std::string x = in;
  for (int64_t i = 0; i < layers; ++i) {
    const std::string lin = script::linear(W, x, path + ".linear" + std::to_string(i));
    W.line(indent, out + " = " + (i + 1 < layers ? "torch.relu(" + lin + ")" : lin));
    x = out;
  }
}

}  // namespace cec::models
