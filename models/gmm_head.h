// Gaussian-mixture action head for continuous actions (manipulation suite, robomimic's GMM):
// 5 modes, tanh means, softplus + 1e-4 scales, mixture logits; low-noise evaluation.
#pragma once
#include <torch/torch.h>

#include <string>

#include "cec/core/rng.h"
#include "models/head_params.h"
#include "models/mlp.h"

namespace cec::models {

namespace script {
class Writer;
}  // namespace script

struct GmmHeadOptions {
  TORCH_ARG(int64_t, action_dim) = 7;
  TORCH_ARG(int64_t, modes) = 5;
  TORCH_ARG(int64_t, hidden) = 400;
  // Linear layers of each of the three MLPs (means, scales, mixture logits), output included:
  // the paper's "2-layer MLP".
  TORCH_ARG(int64_t, layers) = 2;
  TORCH_ARG(double, min_scale) = 1e-4;   // added to softplus so that no scale collapses to 0
  TORCH_ARG(double, eval_scale) = 1e-4;  // every scale at low-noise evaluation (Acme's trick)
  // Orthogonal gain of the means' output layer (release: 0.01, so means start near 0).
  TORCH_ARG(double, mean_last_layer_gain) = 0.01;

 public:
  template <class V>
  void fields(V& v) {
    v("action_dim", action_dim_);
    v("modes", modes_);
    v("hidden", hidden_);
    v("layers", layers_);
    v("min_scale", min_scale_);
    v("eval_scale", eval_scale_);
    v("mean_last_layer_gain", mean_last_layer_gain_);
  }
};

class GmmHeadImpl : public torch::nn::Module {
 public:
  GmmHeadImpl(int64_t in_dim, const GmmHeadOptions& options);

  // x [..., in_dim] -> means_nka, scales_nka [..., modes, action_dim] and mix_logits_nk [..., modes].
  HeadParams forward(const torch::Tensor& x);

  // log p(a) = logsumexp_k [log w_k + sum_a log N(a | mu_ka, s_ka)] for actions [..., action_dim]
  // float; returns [...]. A wrong shape or a non-finite action is an input error.
  torch::Tensor log_prob(const HeadParams& params, const torch::Tensor& actions) const;

  // low_noise: every scale is replaced by eval_scale before sampling (a mode drawn from the
  // mixture weights, then its mean plus 1e-4 noise: effectively that mode's mean); otherwise a
  // full sample of the mixture. Both draw from rng (required). Returns [..., action_dim].
  torch::Tensor act(const HeadParams& params, bool low_noise, core::Rng& rng) const;
  // The mean of the most likely mode (argmax of the mixture logits): a pure function of params,
  // as the exported policy acts (docs/export.md). Returns [..., action_dim].
  torch::Tensor mode_mean(const HeadParams& params) const;

  const GmmHeadOptions& options() const { return options_; }

 private:
  GmmHeadOptions options_;
  Mlp mean_mlp_{nullptr}, scale_mlp_{nullptr}, logit_mlp_{nullptr};
};
TORCH_MODULE(GmmHead);

// TorchScript twins (cec/export). gmm_head_script: forward as lines (at `indent`) that define the
// Dict[str, Tensor] variable `params` = {"means", "scales", "mix_logits"} from the [N, in_dim]
// variable `in`, the head's weights at `path`. gmm_mode_mean_script: mode_mean as the lines,
// ending in `return` ([N, action_dim]), of a method whose argument is `params`.
void gmm_head_script(script::Writer& W, const GmmHeadOptions& options, int indent, const std::string& in,
                     const std::string& path);
void gmm_mode_mean_script(script::Writer& W, const GmmHeadOptions& options, int indent);

}  // namespace cec::models
