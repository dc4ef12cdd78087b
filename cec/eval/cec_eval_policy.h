// The CEC policy (and its same-architecture baselines) as an EvalPolicy: argmax actions for the
// categorical head, the low-noise mode for the GMM head (or, with greedy false, full samples of
// either), the Transformer-XL memory and the previous action carried across the episodes of a run.
#pragma once
#include <string>
#include <vector>

#include "cec/core/rng.h"
#include "cec/eval/eval_policy.h"
#include "models/cec_policy.h"

namespace cec::eval {

class CecEvalPolicy : public EvalPolicy {
 public:
  // reset_each_episode: wipe the memory at every episode start, as the baselines "BC w/ expert
  // data" and "w/o cross-episodic attention" are trained; CEC itself keeps it for the whole run.
  // greedy: argmax actions (the release's evaluation) or the GMM's low-noise evaluation (robomimic's
  // low_noise_eval: a mode drawn from the mixture, its mean plus 1e-4 noise); false: full samples.
  // Every draw of run r comes from its own generator (eval::run_rngs, the evaluation's one rule),
  // so a run's actions do not depend on the batch it was evaluated in.
  // gmm_mode (GMM head, greedy): the mean of the most likely mode instead of the low-noise draw,
  // as the exported policy acts (so `cec eval` and `cec-run-policy` can be compared episode by
  // episode); the tables use the low-noise draw.
  CecEvalPolicy(models::CecPolicy policy, bool reset_each_episode, std::string name, bool greedy = true,
                uint64_t seed = 0, bool gmm_mode = false);
  void begin(int64_t runs, int64_t first_run) override;
  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& episode_start_r) override;
  // Discrete actions: the executed ones become the previous-action input of the next step.
  void executed(const torch::Tensor& actions_r) override;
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
  bool gmm_mode_ = false;
  std::vector<core::Rng> rngs_;  // one per run of the batch
};

}  // namespace cec::eval
