// The CEC policy (and its same-architecture baselines) as an EvalPolicy: argmax actions (or,
// with greedy false, samples), the Transformer-XL memory and the previous action carried across
// the episodes of a run.
#pragma once
#include <string>

#include "cec/core/rng.h"
#include "cec/eval/eval_policy.h"
#include "models/cec_policy.h"

namespace cec::eval {

class CecEvalPolicy : public EvalPolicy {
 public:
  // reset_each_episode: wipe the memory at every episode start, as the baselines "BC w/ expert
  // data" and "w/o cross-episodic attention" are trained; CEC itself keeps it for the whole run.
  // greedy: argmax actions (the release's evaluation); false: actions sampled from the policy, from
  // a generator seeded with `seed` at every begin() (so results depend on the batch of runs).
  CecEvalPolicy(models::CecPolicy policy, bool reset_each_episode, std::string name, bool greedy = true,
                uint64_t seed = 0);
  void begin(int64_t runs) override;
  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& episode_start_r) override;
  std::string name() const override { return name_; }

 private:
  models::CecPolicy policy_;
  bool reset_each_episode_;
  std::string name_;
  models::PolicyState state_;
  torch::Tensor prev_action_r_;
  bool run_start_ = true;
  bool greedy_ = true;
  uint64_t seed_ = 0;
  core::Rng rng_{0};
};

}  // namespace cec::eval
