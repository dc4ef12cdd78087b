// The distribution parameters an action head produces, in one plain struct shared by both heads
// so that the policy, the trainer and the evaluator pass a single type around.
#pragma once
#include <torch/torch.h>

namespace cec::models {

// Exactly the fields of the producing head are defined; leading dims are the caller's ([B, T] in
// training, [B] at evaluation).
struct HeadParams {
  torch::Tensor logits_na;      // categorical: [..., n_actions] unnormalised log-probabilities
  torch::Tensor means_nka;      // gmm: [..., modes, action_dim], tanh-squashed means
  torch::Tensor scales_nka;     // gmm: [..., modes, action_dim], softplus + min_scale (> 0)
  torch::Tensor mix_logits_nk;  // gmm: [..., modes] unnormalised mixture log-weights

  bool is_categorical() const { return logits_na.defined(); }
  bool is_gmm() const { return means_nka.defined(); }
};

}  // namespace cec::models
