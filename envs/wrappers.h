// Env wrappers that change dynamics or reward without touching the task: action repeat (the
// paper's generalisation probe) and Sample Factory's reward shaping.
#pragma once
#include <memory>

#include "envs/env.h"

namespace cec::envs {

// Repeats each action `repeat` times (summing rewards, stopping early when the episode ends). The
// horizon in the spec is divided by `repeat` (rounded up), so it still counts agent steps.
class ActionRepeat : public Env {
 public:
  ActionRepeat(std::unique_ptr<Env> inner, int repeat);
  const Spec& spec() const override { return spec_; }
  const Observation& reset(const EpisodeConfig& config) override;
  StepResult step(int64_t action) override;
  const Observation& observation() const override { return inner_->observation(); }

 private:
  std::unique_ptr<Env> inner_;
  int repeat_;
  Spec spec_;
  int64_t steps_ = 0;
  double return_ = 0.0;
};

// r -> 5*tanh(r/5) for r >= 0 and 0.3 * 5*tanh(r/5) for r < 0 (Sample Factory's DMLab shaping).
// info.raw_reward keeps the unshaped reward; success is unchanged.
float shape_reward(double r);
class RewardShaping : public Env {
 public:
  explicit RewardShaping(std::unique_ptr<Env> inner);
  const Spec& spec() const override { return inner_->spec(); }
  const Observation& reset(const EpisodeConfig& config) override;
  StepResult step(int64_t action) override;
  const Observation& observation() const override { return inner_->observation(); }

 private:
  std::unique_ptr<Env> inner_;
  double return_ = 0.0;
};

}  // namespace cec::envs
