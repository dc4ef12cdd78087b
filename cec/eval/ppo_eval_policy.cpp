// A PPO source agent as an EvalPolicy.
#include "cec/eval/ppo_eval_policy.h"

#include "cec/core/error.h"

namespace cec::eval {

PpoEvalPolicy::PpoEvalPolicy(rl::PpoPolicy policy, std::string name, bool greedy, uint64_t seed,
                             bool reset_each_episode)
    : policy_(std::move(policy)),
      name_(std::move(name)),
      greedy_(greedy),
      seed_(seed),
      reset_each_episode_(reset_each_episode) {}

void PpoEvalPolicy::begin(int64_t runs, int64_t first_run) {
  h_rh_ = policy_.initial_state(runs);
  rng_ = core::Rng(core::mix_seed(core::mix_seed(seed_, 0x77e5), static_cast<uint64_t>(first_run)));
}

torch::Tensor PpoEvalPolicy::act(const std::map<std::string, torch::Tensor>& obs_r,
                                 const torch::Tensor& episode_start_r) {
  const std::string& field = policy_.arch().field;
  auto it = obs_r.find(field);
  if (it == obs_r.end()) {
    std::string have;
    for (const auto& kv : obs_r) have += (have.empty() ? "" : ", ") + kv.first;
    fail_input(name_, "observation field", "'" + field + "' (the field the PPO agent was trained on)", have);
  }
  // begin() set the state of a run's start; without resets it runs on through episode starts.
  const torch::Tensor first_r =
      reset_each_episode_ ? episode_start_r : torch::zeros_like(episode_start_r, torch::kBool);
  rl::PolicyAct out = policy_.act(it->second, h_rh_, first_r, greedy_, &rng_);
  h_rh_ = out.h_nh;
  return out.actions_n;
}

}  // namespace cec::eval
