// Action repeat and reward shaping wrappers.
#include "envs/wrappers.h"

#include <cmath>

#include "cec/core/error.h"

namespace cec::envs {

Wrapper::Wrapper(std::unique_ptr<Env> inner) : inner_(std::move(inner)) {
  check(inner_ != nullptr, "Wrapper: null env");
}

ActionRepeat::ActionRepeat(std::unique_ptr<Env> inner, int repeat) : Wrapper(std::move(inner)), repeat_(repeat) {
  if (repeat < 1) fail_input("ActionRepeat", "action_repeat", "an integer >= 1", std::to_string(repeat));
  spec_ = inner_->spec();
  spec_.horizon = (spec_.horizon + repeat - 1) / repeat;
}

const Observation& ActionRepeat::reset(const EpisodeConfig& config) {
  steps_ = 0;
  return_ = 0.0;
  return inner_->reset(config);
}

StepResult ActionRepeat::step(const Action& action) {
  check_action(spec_, action, "ActionRepeat");
  StepResult out;
  double raw = 0.0, reward = 0.0;
  for (int i = 0; i < repeat_; ++i) {
    StepResult r = inner_->step(action);
    raw += r.info.raw_reward;
    reward += r.reward;
    out = r;
    if (r.done) break;
  }
  ++steps_;
  return_ += reward;
  out.reward = static_cast<float>(reward);
  out.info.raw_reward = raw;
  out.info.episode_step = steps_;
  out.info.episode_return = return_;
  if (!out.done && steps_ >= spec_.horizon) out.done = out.info.timeout = true;
  return out;
}

double shape_reward(double r) {
  const double s = 5.0 * std::tanh(r / 5.0);
  return r < 0 ? 0.3 * s : s;
}

RewardShaping::RewardShaping(std::unique_ptr<Env> inner) : Wrapper(std::move(inner)) {}

const Observation& RewardShaping::reset(const EpisodeConfig& config) {
  return_ = 0.0;
  return inner_->reset(config);
}

StepResult RewardShaping::step(const Action& action) {
  StepResult r = inner_->step(action);
  r.reward = static_cast<float>(shape_reward(r.reward));
  return_ += r.reward;
  r.info.episode_return = return_;
  return r;
}

}  // namespace cec::envs
