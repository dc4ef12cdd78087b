// What the evaluator drives: a policy acting for a batch of independent evaluation runs, one step
// at a time, keeping whatever memory it has across the episodes of each run.
#pragma once
#include <torch/torch.h>

#include <map>
#include <string>

namespace cec::eval {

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
  virtual std::string name() const = 0;
};

}  // namespace cec::eval
