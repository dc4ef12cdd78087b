// The CEC policy as an EvalPolicy.
#include "cec/eval/cec_eval_policy.h"

namespace cec::eval {

CecEvalPolicy::CecEvalPolicy(models::CecPolicy policy, bool reset_each_episode, std::string name, bool greedy,
                             uint64_t seed, bool gmm_mode)
    : policy_(std::move(policy)),
      reset_each_episode_(reset_each_episode),
      name_(std::move(name)),
      greedy_(greedy),
      seed_(seed),
      gmm_mode_(gmm_mode) {
  policy_->eval();
}

void CecEvalPolicy::begin(int64_t runs, int64_t first_run) {
  state_ = policy_->initial_state(runs);
  // -1: "no previous action" at the start of a run, as at the start of a training sequence.
  prev_action_r_ = torch::full({runs}, -1, torch::kInt64);
  run_start_ = true;
  rngs_ = run_rngs(seed_, runs, first_run);
}

torch::Tensor CecEvalPolicy::act(const std::map<std::string, torch::Tensor>& obs_r,
                                 const torch::Tensor& episode_start_r) {
  torch::NoGradGuard no_grad;
  torch::Tensor first_r = reset_each_episode_ ? episode_start_r.clone()
                                              : torch::full_like(episode_start_r, run_start_);
  run_start_ = false;
  // Without cross-episodic attention an episode start is a sequence start in training too: the
  // previous action is "none" there.
  if (reset_each_episode_) prev_action_r_.masked_fill_(episode_start_r, -1);
  models::ObsMap obs;
  for (const auto& key : policy_->observation_spec()) {
    auto it = obs_r.find(key.key);
    if (it != obs_r.end()) obs[key.key] = it->second;
  }
  const models::HeadParams params = policy_->step(obs, prev_action_r_, first_r, state_);
  if (params.is_gmm() && greedy_ && gmm_mode_) return policy_->most_likely_action(params).to(torch::kFloat32);
  if (params.is_categorical() && greedy_) {
    prev_action_r_ = policy_->sample(params, true, nullptr).to(torch::kInt64).clone();
    return prev_action_r_;
  }
  std::vector<torch::Tensor> rows;
  const int64_t runs = static_cast<int64_t>(rngs_.size());
  for (int64_t r = 0; r < runs; ++r) rows.push_back(policy_->sample(params.rows(r), greedy_, &rngs_[r]));
  const torch::Tensor actions_r = torch::cat(rows, 0);
  if (params.is_gmm()) return actions_r.to(torch::kFloat32);
  prev_action_r_ = actions_r.to(torch::kInt64).clone();
  return prev_action_r_;
}

void CecEvalPolicy::executed(const torch::Tensor& actions_r) {
  if (actions_r.is_floating_point()) return;  // continuous heads take no previous action
  prev_action_r_ = actions_r.to(torch::kInt64).clone();
}

}  // namespace cec::eval
