// GMM head: three MLPs (release layout), diagonal-Gaussian mixture log-density and sampling.
#include "models/gmm_head.h"

#include <cmath>
#include <vector>

#include "cec/core/error.h"
#include "models/categorical_head.h"
#include "models/script_writer.h"

namespace cec::models {

GmmHeadImpl::GmmHeadImpl(int64_t in_dim, const GmmHeadOptions& options) : options_(options) {
  check(options_.action_dim() >= 1 && options_.modes() >= 1, "GmmHead: action_dim and modes must be >= 1");
  const int64_t ka = options_.modes() * options_.action_dim();
  mean_mlp_ = register_module(
      "mean_mlp", Mlp(MlpOptions(in_dim, options_.hidden(), ka, options_.layers())
                          .last_layer_gain(options_.mean_last_layer_gain())));
  // Scales and logits keep a unit-gain output layer: the release initialises only the means small.
  scale_mlp_ = register_module(
      "scale_mlp", Mlp(MlpOptions(in_dim, options_.hidden(), ka, options_.layers()).last_layer_gain(1.0)));
  logit_mlp_ = register_module(
      "logit_mlp", Mlp(MlpOptions(in_dim, options_.hidden(), options_.modes(), options_.layers()).last_layer_gain(1.0)));
}

HeadParams GmmHeadImpl::forward(const torch::Tensor& x) {
  auto shape = x.sizes().slice(0, x.dim() - 1).vec();
  shape.push_back(options_.modes());
  shape.push_back(options_.action_dim());
  HeadParams p;
  p.means_nka = torch::tanh(mean_mlp_->forward(x)).reshape(shape);
  p.scales_nka = (torch::softplus(scale_mlp_->forward(x)) + options_.min_scale()).reshape(shape);
  p.mix_logits_nk = logit_mlp_->forward(x);
  return p;
}

torch::Tensor GmmHeadImpl::log_prob(const HeadParams& params, const torch::Tensor& actions) const {
  check(params.is_gmm(), "GmmHead::log_prob: params are not a Gaussian mixture");
  const auto& mu = params.means_nka;
  auto expected = mu.sizes().slice(0, mu.dim() - 2).vec();
  expected.push_back(options_.action_dim());
  if (actions.sizes() != torch::IntArrayRef(expected))
    fail_input("GmmHead::log_prob", "actions", "shape " + c10::str(torch::IntArrayRef(expected)),
               c10::str(actions.sizes()));
  if (!actions.is_floating_point())
    fail_input("GmmHead::log_prob", "actions", "a floating-point tensor",
               std::string(c10::toString(actions.scalar_type())));
  if (!torch::isfinite(actions).all().item<bool>())
    fail_input("GmmHead::log_prob", "actions", "finite values", "NaN or inf");
  const auto a = actions.to(mu.scalar_type()).unsqueeze(-2);  // [..., 1, A]
  const auto& s = params.scales_nka;
  const auto z = (a - mu) / s;
  const double half_log_2pi = 0.5 * std::log(2.0 * M_PI);
  const auto log_n_nk = (-0.5 * z * z - torch::log(s) - half_log_2pi).sum(-1);
  return torch::logsumexp(torch::log_softmax(params.mix_logits_nk, -1) + log_n_nk, -1);
}

torch::Tensor GmmHeadImpl::mode_mean(const HeadParams& params) const {
  check(params.is_gmm(), "GmmHead::mode_mean: params are not a Gaussian mixture");
  const int64_t k = options_.modes(), a_dim = options_.action_dim();
  auto out_shape = params.mix_logits_nk.sizes().slice(0, params.mix_logits_nk.dim() - 1).vec();
  out_shape.push_back(a_dim);
  const auto mu_nka = params.means_nka.detach().reshape({-1, k, a_dim});
  const int64_t n = mu_nka.size(0);
  const auto mode_n = params.mix_logits_nk.detach().reshape({n, k}).argmax(-1);
  return mu_nka.gather(1, mode_n.view({n, 1, 1}).expand({n, 1, a_dim})).squeeze(1).reshape(out_shape);
}

torch::Tensor GmmHeadImpl::act(const HeadParams& params, bool low_noise, core::Rng& rng) const {
  check(params.is_gmm(), "GmmHead::act: params are not a Gaussian mixture");
  const int64_t k = options_.modes(), a_dim = options_.action_dim();
  const auto lead = params.mix_logits_nk.sizes().slice(0, params.mix_logits_nk.dim() - 1).vec();
  const auto mu_nka = params.means_nka.detach().reshape({-1, k, a_dim});
  const int64_t n = mu_nka.size(0);
  const auto mode_n = sample_rows(torch::softmax(params.mix_logits_nk.detach().reshape({n, k}), -1), rng);
  const auto pick = mode_n.view({n, 1, 1}).expand({n, 1, a_dim});
  const auto mean_na = mu_nka.gather(1, pick).squeeze(1);
  const auto scale_na = low_noise ? torch::full_like(mean_na, options_.eval_scale())
                                  : params.scales_nka.detach().reshape({-1, k, a_dim}).gather(1, pick).squeeze(1);
  std::vector<float> noise(static_cast<size_t>(n * a_dim));
  for (auto& x : noise) x = static_cast<float>(rng.normal());
  const auto eps_na = torch::tensor(noise).reshape({n, a_dim}).to(mean_na.options());
  auto out_shape = lead;
  out_shape.push_back(a_dim);
  return (mean_na + scale_na * eps_na).reshape(out_shape);
}

void gmm_head_script(script::Writer& W, const GmmHeadOptions& options, int indent, const std::string& in,
                     const std::string& path) {
  const std::string shape = "[" + in + ".size(0), " + std::to_string(options.modes()) + ", " +
                            std::to_string(options.action_dim()) + "]";
  mlp_script(W, indent, "m", in, path + ".mean_mlp", options.layers());
  mlp_script(W, indent, "s", in, path + ".scale_mlp", options.layers());
  mlp_script(W, indent, "mix", in, path + ".logit_mlp", options.layers());
  W.line(indent, "means = torch.tanh(m).reshape(" + shape + ")");
  W.line(indent, "scales = (torch.softplus(s, 1, 20) + " + script::num(options.min_scale()) + ").reshape(" + shape + ")");
  W.line(indent, "params: Dict[str, Tensor] = {\"means\": means, \"scales\": scales, \"mix_logits\": mix}");
}

void gmm_mode_mean_script(script::Writer& W, const GmmHeadOptions& options, int indent) {
  W.line(indent, "# Deterministic action: the mean of the most likely mode (docs/export.md).");
  W.line(indent, "means = params[\"means\"]");
  W.line(indent, "mode = params[\"mix_logits\"].argmax(-1)");
  W.line(indent, "pick = mode.reshape([means.size(0), 1, 1]).expand([means.size(0), 1, " +
                     std::to_string(options.action_dim()) + "])");
  W.line(indent, "return means.gather(1, pick).squeeze(1)");
}

}  // namespace cec::models
