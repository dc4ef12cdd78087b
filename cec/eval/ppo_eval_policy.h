// A PPO source agent (the RL oracles) as an EvalPolicy: greedy actions, its GRU state reset at
// every episode start, as it was trained.
#pragma once
#include <string>

#include "cec/eval/eval_policy.h"
#include "cec/rl/ppo_policy.h"

namespace cec::eval {

class PpoEvalPolicy : public EvalPolicy {
 public:
  PpoEvalPolicy(rl::PpoPolicy policy, std::string name);
  void begin(int64_t runs) override;
  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& episode_start_r) override;
  std::string name() const override { return name_; }

 private:
  rl::PpoPolicy policy_;
  std::string name_;
  torch::Tensor h_rh_;
};

}  // namespace cec::eval
