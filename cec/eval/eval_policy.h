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
  // Starts `runs` fresh runs: empty memory, no previous action.
  virtual void begin(int64_t runs) = 0;
  // obs_r: observation field -> [R, ...] (the env's dtypes, images uint8 CHW); episode_start_r:
  // [R] bool, true on the first step of an episode (of every episode, not only the run's first).
  // Returns [R] int64 actions. Row r's action may depend only on row r's inputs so far: that is
  // what makes batched and one-at-a-time evaluation agree.
  virtual torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r,
                            const torch::Tensor& episode_start_r) = 0;
  virtual std::string name() const = 0;
};

}  // namespace cec::eval
