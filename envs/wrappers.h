// Env wrappers that change dynamics or reward without touching the task: action repeat (the
// paper's generalisation probe) and Sample Factory's reward shaping.
#pragma once
#include <memory>

#include "envs/env.h"

namespace cec::envs {

// Base of wrappers: forwards everything to the wrapped env, which stays reachable (inner()) so
// that tools such as the maze oracle can find the task underneath.
class Wrapper : public Env {
 public:
  explicit Wrapper(std::unique_ptr<Env> inner);
  const Spec& spec() const override { return inner_->spec(); }
  const Observation& reset(const EpisodeConfig& config) override { return inner_->reset(config); }
  StepResult step(const Action& action) override { return inner_->step(action); }
  const Observation& observation() const override { return inner_->observation(); }
  Env& inner() { return *inner_; }
  const Env& inner() const { return *inner_; }

 protected:
  std::unique_ptr<Env> inner_;
};

// Repeats each action `repeat` times (summing rewards, stopping early when the episode ends). The
// spec's horizon is the inner horizon divided by `repeat` (rounded up): it counts agent steps.
class ActionRepeat : public Wrapper {
 public:
  ActionRepeat(std::unique_ptr<Env> inner, int repeat);
  const Spec& spec() const override { return spec_; }
  const Observation& reset(const EpisodeConfig& config) override;
  StepResult step(const Action& action) override;

 private:
  int repeat_;
  Spec spec_;
  int64_t steps_ = 0;
  double return_ = 0.0;
};

// r -> 5*tanh(r/5) for r >= 0 and 0.3 * 5*tanh(r/5) for r < 0 (Sample Factory's DMLab shaping).
double shape_reward(double r);

// Applies shape_reward; info.raw_reward keeps the unshaped reward and success is unchanged.
class RewardShaping : public Wrapper {
 public:
  explicit RewardShaping(std::unique_ptr<Env> inner);
  const Observation& reset(const EpisodeConfig& config) override;
  StepResult step(const Action& action) override;

 private:
  double return_ = 0.0;
};

}  // namespace cec::envs
