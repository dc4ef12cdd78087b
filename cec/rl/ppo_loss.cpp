// The PPO objective: clipped surrogate, clipped value loss and entropy bonus.
#include "cec/rl/ppo_loss.h"

#include "cec/core/error.h"

namespace cec::rl {

PpoLossTerms ppo_loss(const torch::Tensor& new_logp_m, const torch::Tensor& old_logp_m,
                      const torch::Tensor& advantages_m, const torch::Tensor& new_values_m,
                      const torch::Tensor& old_values_m, const torch::Tensor& returns_m,
                      const torch::Tensor& entropy_m, const PpoLossOptions& opt) {
  const auto M = new_logp_m.sizes();
  check(new_logp_m.dim() == 1 && old_logp_m.sizes() == M && advantages_m.sizes() == M &&
            new_values_m.sizes() == M && old_values_m.sizes() == M && returns_m.sizes() == M &&
            entropy_m.sizes() == M,
        "ppo_loss: every input must be a [M] tensor of the same length");
  PpoLossTerms out;
  const auto log_ratio = new_logp_m - old_logp_m;
  const auto ratio = log_ratio.exp();
  const auto surr1 = ratio * advantages_m;
  const auto surr2 = ratio.clamp(1.0 - opt.clip, 1.0 + opt.clip) * advantages_m;
  out.policy = -torch::min(surr1, surr2).mean();

  const auto err = (new_values_m - returns_m).pow(2);
  if (opt.value_clip > 0) {
    const auto v_clipped =
        old_values_m + (new_values_m - old_values_m).clamp(-opt.value_clip, opt.value_clip);
    out.value = 0.5 * torch::max(err, (v_clipped - returns_m).pow(2)).mean();
  } else {
    out.value = 0.5 * err.mean();
  }
  out.entropy = entropy_m.mean();
  out.total = out.policy + opt.value_coef * out.value - opt.entropy_coef * out.entropy;

  torch::NoGradGuard no_grad;
  out.clip_fraction = ((ratio - 1.0).abs() > opt.clip).to(torch::kFloat32).mean().item<double>();
  out.approx_kl = (-log_ratio).mean().item<double>();
  return out;
}

}  // namespace cec::rl
