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
  // Rows [begin, begin + n) of the leading dim (views, no copy).
  HeadParams rows(int64_t begin, int64_t n = 1) const {
    auto cut = [&](const torch::Tensor& t) { return t.defined() ? t.narrow(0, begin, n) : t; };
    return {cut(logits_na), cut(means_nka), cut(scales_nka), cut(mix_logits_nk)};
  }
};

}  // namespace cec::models
