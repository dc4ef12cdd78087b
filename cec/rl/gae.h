// Generalised Advantage Estimation (Schulman et al. 2016) over a rollout of T steps of N envs,
// with episode boundaries inside the rollout: no credit flows across a `done`.
#pragma once
#include <torch/torch.h>

namespace cec::rl {

struct GaeResult {
  torch::Tensor advantages_tn;  // [T, N]
  torch::Tensor returns_tn;     // [T, N] = advantages + values (the critic's regression target)
};

// rewards_tn, values_tn, dones_tn: [T, N]; dones_tn[t] = 1 when the episode ended with the action
// of step t (the observation at t+1 then starts a new episode). last_values_n: [N], the critic's
// value of the observation after the last step (bootstrap for unfinished episodes).
//   delta_t = r_t + gamma * V_{t+1} * (1 - done_t) - V_t
//   A_t     = delta_t + gamma * lambda * (1 - done_t) * A_{t+1}
GaeResult compute_gae(const torch::Tensor& rewards_tn, const torch::Tensor& values_tn,
                      const torch::Tensor& dones_tn, const torch::Tensor& last_values_n, double gamma,
                      double lambda);

}  // namespace cec::rl
