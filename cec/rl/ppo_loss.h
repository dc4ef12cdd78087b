// The PPO objective (Schulman et al. 2017) on a minibatch of flattened rollout steps: clipped
// surrogate, clipped value loss, entropy bonus. Advantage normalisation is the caller's choice.
#pragma once
#include <torch/torch.h>

namespace cec::rl {

struct PpoLossOptions {
  double clip = 0.2;         // epsilon of the ratio clip
  double value_clip = 0.2;   // <= 0: plain squared error, else PPO2-style clipped value loss
  double value_coef = 0.5;   // weight of the value loss in the total
  double entropy_coef = 0.01;
};

struct PpoLossTerms {
  torch::Tensor total;        // policy + value_coef * value - entropy_coef * entropy (scalar)
  torch::Tensor policy;       // -mean(min(ratio * A, clip(ratio) * A))
  torch::Tensor value;        // 0.5 * mean(max((V - R)^2, (V_clip - R)^2))
  torch::Tensor entropy;      // mean entropy of the action distribution
  double clip_fraction = 0;   // share of steps where |ratio - 1| > clip (diagnostic)
  double approx_kl = 0;       // mean(old_logp - new_logp) (diagnostic)
};

// All inputs are [M]. new_* carry gradients; old_* and advantages/returns are constants.
PpoLossTerms ppo_loss(const torch::Tensor& new_logp_m, const torch::Tensor& old_logp_m,
                      const torch::Tensor& advantages_m, const torch::Tensor& new_values_m,
                      const torch::Tensor& old_values_m, const torch::Tensor& returns_m,
                      const torch::Tensor& entropy_m, const PpoLossOptions& opt);

}  // namespace cec::rl
