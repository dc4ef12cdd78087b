// The recurrent actor-critic: the encoder runs once over all T*N observations of a chunk, the
// GRU runs through time as one fused function (cec/rl/gru_sequence.h) with the state masked at
// episode starts.
#include "cec/rl/actor_critic.h"

#include "cec/core/error.h"
#include "cec/rl/gru_sequence.h"

namespace cec::rl {

ActorCriticImpl::ActorCriticImpl(torch::nn::AnyModule encoder, ActorCriticOptions options)
    : options_(options), encoder_(std::move(encoder)) {
  check(options_.feature_dim() > 0 && options_.num_actions() > 0 && options_.hidden() > 0,
        "ActorCritic: feature_dim, num_actions and hidden must be positive");
  register_module("encoder", encoder_.ptr());
  core_ = register_module("core", torch::nn::GRUCell(options_.feature_dim(), options_.hidden()));
  actor_ = register_module("actor", torch::nn::Linear(options_.hidden(), options_.num_actions()));
  critic_ = register_module("critic", torch::nn::Linear(options_.hidden(), 1));
  // Small initial policy logits keep the first policy close to uniform (Andrychowicz et al. 2021),
  // which matters for exploration in sparse-reward mazes.
  torch::NoGradGuard no_grad;
  torch::nn::init::orthogonal_(actor_->weight, 0.01);
  actor_->bias.zero_();
  torch::nn::init::orthogonal_(critic_->weight, 1.0);
  critic_->bias.zero_();
}

torch::Tensor ActorCriticImpl::initial_state(int64_t n) const {
  return torch::zeros({n, options_.hidden()}, actor_->weight.options());
}

namespace {
// Image batches [B, C, H, W] enter the encoder channels-last (NHWC): the layout oneDNN's
// convolutions run natively, so no reorder per convolution and faster kernels (the IMPALA CNN's
// forward at 72x96 took about half the time per frame in `cec bench ppo`, docs/benchmarks.md).
// The same values, only another memory order.
torch::Tensor nhwc(const torch::Tensor& obs_bchw) {
  return obs_bchw.dim() == 4 ? obs_bchw.contiguous(at::MemoryFormat::ChannelsLast) : obs_bchw;
}
}  // namespace

ActorCriticStep ActorCriticImpl::step(const torch::Tensor& obs_n, const torch::Tensor& h_nh,
                                      const torch::Tensor& first_n) {
  const auto feat_nf = encoder_.forward(nhwc(obs_n));
  const auto h = recur(feat_nf.unsqueeze(0), h_nh, first_n.unsqueeze(0))[0];
  return {actor_(h), critic_(h).squeeze(1), h};
}

ActorCriticUnroll ActorCriticImpl::unroll(const torch::Tensor& obs_tn, const torch::Tensor& h0_nh,
                                          const torch::Tensor& first_tn) {
  const int64_t T = obs_tn.size(0), N = obs_tn.size(1);
  check(first_tn.size(0) == T && first_tn.size(1) == N && h0_nh.size(0) == N,
        "ActorCritic::unroll: obs [T, N, ...], first [T, N] and h0 [N, H] disagree");
  const auto feat_tnf = encoder_.forward(nhwc(obs_tn.flatten(0, 1))).view({T, N, -1});
  const auto h_tnh = recur(feat_tnf, h0_nh, first_tn);
  return {actor_(h_tnh), critic_(h_tnh).squeeze(2), h_tnh[T - 1]};
}

torch::Tensor ActorCriticImpl::recur(const torch::Tensor& feat_tnf, const torch::Tensor& h0_nh,
                                    const torch::Tensor& first_tn) {
  const auto keep_tn = first_tn.logical_not().to(h0_nh.dtype());
  if (feat_tnf.device().is_cpu())
    return gru_sequence(feat_tnf, h0_nh, keep_tn, core_->weight_ih, core_->weight_hh, core_->bias_ih, core_->bias_hh);
  // Other devices: the cell stepped through time (the fused recurrence is CPU code).
  std::vector<torch::Tensor> hs;
  auto h = h0_nh;
  for (int64_t t = 0; t < feat_tnf.size(0); ++t) {
    h = core_(feat_tnf[t], h * keep_tn[t].unsqueeze(1));
    hs.push_back(h);
  }
  return torch::stack(hs);
}

}  // namespace cec::rl
