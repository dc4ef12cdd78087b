// The recurrent actor-critic of the PPO source agents: encoder -> GRU core -> categorical actor
// and scalar critic. The GRU state is passed explicitly and reset where an episode starts.
#pragma once
#include <torch/torch.h>

namespace cec::rl {

struct ActorCriticOptions {
  ActorCriticOptions(int64_t feature_dim, int64_t num_actions)
      : feature_dim_(feature_dim), num_actions_(num_actions) {}
  TORCH_ARG(int64_t, feature_dim);    // width of the encoder output
  TORCH_ARG(int64_t, num_actions);
  TORCH_ARG(int64_t, hidden) = 256;   // GRU state width (the paper's agents use 256)
};

struct ActorCriticStep {
  torch::Tensor logits_na;  // [N, A]
  torch::Tensor value_n;    // [N]
  torch::Tensor h_nh;       // [N, H] state after this step
};

struct ActorCriticUnroll {
  torch::Tensor logits_tna;  // [T, N, A]
  torch::Tensor values_tn;   // [T, N]
  torch::Tensor h_nh;        // [N, H] state after the last step
};

class ActorCriticImpl : public torch::nn::Module {
 public:
  // `encoder` maps a batch of observations [B, ...] to features [B, feature_dim].
  ActorCriticImpl(torch::nn::AnyModule encoder, ActorCriticOptions options);

  torch::Tensor initial_state(int64_t n) const;
  // One step for N envs. first_n [N] bool: the observation starts an episode, so the state is
  // zeroed before it is read.
  ActorCriticStep step(const torch::Tensor& obs_n, const torch::Tensor& h_nh, const torch::Tensor& first_n);
  // T steps of N envs through time (backpropagation through the whole chunk). obs_tn [T, N, ...],
  // h0_nh the state carried into the chunk, first_tn [T, N] the episode starts inside it.
  ActorCriticUnroll unroll(const torch::Tensor& obs_tn, const torch::Tensor& h0_nh,
                           const torch::Tensor& first_tn);

  const ActorCriticOptions& options() const { return options_; }

 private:
  // The GRU through T steps: features [T, N, F], state [N, H], episode starts [T, N] -> [T, N, H].
  torch::Tensor recur(const torch::Tensor& feat_tnf, const torch::Tensor& h0_nh, const torch::Tensor& first_tn);

  ActorCriticOptions options_;
  torch::nn::AnyModule encoder_;
  torch::nn::GRUCell core_{nullptr};
  torch::nn::Linear actor_{nullptr}, critic_{nullptr};
};
TORCH_MODULE(ActorCritic);

}  // namespace cec::rl
