// A PPO source agent (the RL oracles) as an EvalPolicy: greedy actions (or, with greedy false,
// samples as it acted while learning, from one generator per batch of runs seeded with the
// batch's first run), its GRU state reset at every episode start, as trained, or (reset_each_episode
// false) only at a run's start: carried across the run's episodes.
#pragma once
#include <string>

#include "cec/core/rng.h"
#include "cec/eval/eval_policy.h"
#include "cec/rl/ppo_policy.h"

namespace cec::eval {

class PpoEvalPolicy : public EvalPolicy {
 public:
  PpoEvalPolicy(rl::PpoPolicy policy, std::string name, bool greedy = true, uint64_t seed = 0,
                bool reset_each_episode = true);
  void begin(int64_t runs, int64_t first_run) override;
  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& episode_start_r) override;
  std::string name() const override { return name_; }
  bool scored_by_window() const override { return false; }  // the paper scores oracles by plain success

 private:
  rl::PpoPolicy policy_;
  std::string name_;
  torch::Tensor h_rh_;
  bool greedy_ = true;
  uint64_t seed_ = 0;
  bool reset_each_episode_ = true;
  core::Rng rng_{0};
};

}  // namespace cec::eval
