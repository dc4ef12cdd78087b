// The CEC policy (and its same-architecture baselines) as an EvalPolicy: argmax actions, the
// Transformer-XL memory and the previous action carried across the episodes of a run.
#pragma once
#include <string>

#include "cec/eval/eval_policy.h"
#include "models/cec_policy.h"

namespace cec::eval {

class CecEvalPolicy : public EvalPolicy {
 public:
  // reset_each_episode: wipe the memory at every episode start, as the baselines "BC w/ expert
  // data" and "w/o cross-episodic attention" are trained; CEC itself keeps it for the whole run.
  CecEvalPolicy(models::CecPolicy policy, bool reset_each_episode, std::string name);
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
};

}  // namespace cec::eval
