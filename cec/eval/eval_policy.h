// What the evaluator drives: a policy acting for a batch of independent evaluation runs, one step
// at a time, keeping whatever memory it has across the episodes of each run.
#pragma once
#include <torch/torch.h>

#include <map>
#include <string>
#include <vector>

#include "cec/core/rng.h"

namespace cec::eval {

// The evaluation's one rule for a policy's own random draws (GMM low-noise modes, sampled actions,
// BCQ's proposals): run r of an evaluation with seed `seed` draws from
// core::Rng(mix_seed(mix_seed(seed, 0x5a3e), r)), r the global run index, so a run's actions do
// not depend on the batch it was evaluated in. Returns the generators of runs first_run ..
// first_run + runs - 1. (The envs' episodes follow their own rule, EvaluatorOptions.)
std::vector<core::Rng> run_rngs(uint64_t seed, int64_t runs, int64_t first_run);

class EvalPolicy {
 public:
  virtual ~EvalPolicy() = default;
  // Starts `runs` fresh runs, the evaluation's runs first_run .. first_run + runs - 1: empty
  // memory, no previous action. Per-run randomness derives from the global run index, so a run's
  // actions do not depend on which batch it was evaluated in.
  virtual void begin(int64_t runs, int64_t first_run) = 0;
  // obs_r: observation field -> [R, ...] (the env's dtypes, images uint8 CHW); episode_start_r:
  // [R] bool, true on the first step of an episode (of every episode, not only the run's first).
  // Returns [R] int64 actions (discrete envs) or [R, A] float actions (continuous envs, A the
  // env's action dimension). Row r's action may depend only on row r's inputs so far: that is
  // what makes batched and one-at-a-time evaluation agree.
  virtual torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r,
                            const torch::Tensor& episode_start_r) = 0;
  // After every env step: reward_r [R] float32, the task reward (before any shaping, as the episode
  // stores record it) each run received for the action act() returned, 0 for runs no longer
  // playing; done_r [R] bool, true where that action ended the episode (the next act() then has
  // episode_start true for that run). For policies conditioned on rewards (AT); ignored by default.
  virtual void observe(const torch::Tensor& reward_r, const torch::Tensor& done_r) {
    (void)reward_r;
    (void)done_r;
  }
  // Called after act() when the env executed other actions than it returned (the teacher's
  // actions of a demonstration prompt, EvaluatorOptions::prompt_episodes), actions_r like act()'s
  // result: a policy that feeds its previous action back (CEC) takes these as its previous action.
  // Ignored by default.
  virtual void executed(const torch::Tensor& actions_r) { (void)actions_r; }
  virtual std::string name() const = 0;
  // Which score the paper reports for this kind of policy: the in-context methods (CEC and its
  // ablations) by the maximum success over sliding windows of test episodes; RL oracles and the
  // baselines (DT, AT, BC-RNN, BCQ, CQL) by the plain success rate over the test episodes.
  virtual bool scored_by_window() const { return true; }
};

}  // namespace cec::eval
