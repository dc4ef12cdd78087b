// Categorical head: MLP logits, log-probabilities by log_softmax, inverse-CDF sampling.
#include "models/categorical_head.h"

#include <vector>

#include "cec/core/error.h"
#include "models/script_writer.h"

namespace cec::models {

CategoricalHeadImpl::CategoricalHeadImpl(int64_t in_dim, const CategoricalHeadOptions& options)
    : options_(options) {
  check(options_.n_actions() >= 1, "CategoricalHead: n_actions must be >= 1");
  mlp_ = register_module("mlp", Mlp(MlpOptions(in_dim, options_.hidden(), options_.n_actions(), options_.layers())
                                        .last_layer_gain(options_.last_layer_gain())));
}

HeadParams CategoricalHeadImpl::forward(const torch::Tensor& x) {
  HeadParams p;
  p.logits_na = mlp_->forward(x);
  return p;
}

torch::Tensor CategoricalHeadImpl::log_prob(const HeadParams& params, const torch::Tensor& actions) const {
  check(params.is_categorical(), "CategoricalHead::log_prob: params are not categorical");
  const auto& logits = params.logits_na;
  const auto lead = logits.sizes().slice(0, logits.dim() - 1);
  if (actions.scalar_type() != torch::kLong)
    fail_input("CategoricalHead::log_prob", "actions", "int64", std::string(c10::toString(actions.scalar_type())));
  if (actions.sizes() != lead)
    fail_input("CategoricalHead::log_prob", "actions", "shape " + c10::str(lead), c10::str(actions.sizes()));
  if (actions.numel() > 0) {
    const int64_t lo = actions.min().item<int64_t>(), hi = actions.max().item<int64_t>();
    if (lo < 0 || hi >= options_.n_actions())
      fail_input("CategoricalHead::log_prob", "actions",
                 "values in [0, " + std::to_string(options_.n_actions()) + ")",
                 "range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return torch::log_softmax(logits, -1).gather(-1, actions.unsqueeze(-1)).squeeze(-1);
}

torch::Tensor CategoricalHeadImpl::entropy(const HeadParams& params) const {
  check(params.is_categorical(), "CategoricalHead::entropy: params are not categorical");
  const auto logp = torch::log_softmax(params.logits_na, -1);
  return -(logp.exp() * logp).sum(-1);
}

torch::Tensor CategoricalHeadImpl::act(const HeadParams& params, bool deterministic, core::Rng* rng) const {
  check(params.is_categorical(), "CategoricalHead::act: params are not categorical");
  const auto& logits = params.logits_na;
  if (deterministic) return logits.argmax(-1);
  check(rng != nullptr, "CategoricalHead::act: sampling needs a generator (rng is null)");
  const auto lead = logits.sizes().slice(0, logits.dim() - 1).vec();
  const auto probs = torch::softmax(logits.detach().reshape({-1, logits.size(-1)}), -1);
  return sample_rows(probs, *rng).reshape(lead);
}

torch::Tensor sample_rows(const torch::Tensor& probs_nk, core::Rng& rng) {
  const int64_t n = probs_nk.size(0), k = probs_nk.size(1);
  std::vector<double> u(static_cast<size_t>(n));
  for (auto& x : u) x = rng.uniform();
  const auto u_n1 = torch::tensor(u, torch::kFloat64).reshape({n, 1});
  const auto cdf_nk = probs_nk.to(torch::kCPU, torch::kFloat64).cumsum(-1);
  // The first index whose CDF exceeds u; the clamp guards against a CDF that rounds below 1.
  const auto idx = (cdf_nk <= u_n1).sum(-1).clamp_max(k - 1);
  return idx.to(probs_nk.device());
}

void categorical_head_script(script::Writer& W, const CategoricalHeadOptions& options, int indent, const std::string& in,
                             const std::string& path) {
  mlp_script(W, indent, "logits", in, path + ".mlp", options.layers());
  W.line(indent, "params: Dict[str, Tensor] = {\"logits\": logits}");
}

void categorical_action_script(script::Writer& W, int indent) {
  W.line(indent, "# Deterministic action: the argmax of the logits (the paper's evaluation).");
  W.line(indent, "return params[\"logits\"].argmax(-1)");
}

}  // namespace cec::models
