// Categorical action head for discrete actions (maze suite): a ReLU MLP (hidden 128, 3 Linear
// layers, paper appendix) to logits, with log_prob / entropy for the loss and argmax or sampling.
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

struct CategoricalHeadOptions {
  TORCH_ARG(int64_t, n_actions) = 7;  // Goal Maze / Irreversible Path: 7; Watermaze: 15
  TORCH_ARG(int64_t, hidden) = 128;
  TORCH_ARG(int64_t, layers) = 3;  // Linear layers, output layer included
  // Orthogonal gain of the output layer: 0.01 starts the policy near uniform (release).
  TORCH_ARG(double, last_layer_gain) = 0.01;

 public:
  template <class V>
  void fields(V& v) {
    v("n_actions", n_actions_);
    v("hidden", hidden_);
    v("layers", layers_);
    v("last_layer_gain", last_layer_gain_);
  }
};

class CategoricalHeadImpl : public torch::nn::Module {
 public:
  CategoricalHeadImpl(int64_t in_dim, const CategoricalHeadOptions& options);

  // x [..., in_dim] -> params with logits_na [..., n_actions].
  HeadParams forward(const torch::Tensor& x);

  // log pi(a) for actions [...] int64 in [0, n_actions); returns [...]. Actions out of range are
  // an input error (they would silently index another action otherwise).
  torch::Tensor log_prob(const HeadParams& params, const torch::Tensor& actions) const;
  // Entropy of each distribution, [...].
  torch::Tensor entropy(const HeadParams& params) const;
  // deterministic: argmax (paper's evaluation); otherwise a draw from the distribution using rng
  // (required then). Returns [...] int64.
  torch::Tensor act(const HeadParams& params, bool deterministic, core::Rng* rng) const;

  const CategoricalHeadOptions& options() const { return options_; }

 private:
  CategoricalHeadOptions options_;
  Mlp mlp_{nullptr};
};
TORCH_MODULE(CategoricalHead);

// TorchScript twins (cec/export). categorical_head_script: forward as lines (at `indent`) that
// define the Dict[str, Tensor] variable `params` = {"logits": [N, n_actions]} from the [N, in_dim]
// variable `in`, the head's weights at `path`. categorical_action_script: act(deterministic=true)
// (the argmax) as the lines, ending in `return`, of a method whose argument is `params`.
void categorical_head_script(script::Writer& W, const CategoricalHeadOptions& options, int indent, const std::string& in,
                             const std::string& path);
void categorical_action_script(script::Writer& W, int indent);

// One index per row of probs_nk [N, K] (rows sum to 1) by inverse-CDF sampling with rng; shared
// by the categorical head and the GMM's mode choice. Returns [N] int64 on probs' device.
torch::Tensor sample_rows(const torch::Tensor& probs_nk, core::Rng& rng);

}  // namespace cec::models
