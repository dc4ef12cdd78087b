// Validation of PPO options and the plan of levels a run trains through.
#include "cec/rl/ppo_options.h"

#include <cmath>

#include "cec/core/device.h"
#include "cec/core/error.h"

namespace cec::rl {

PpoOptions PpoOptions::cpu_small() {
  PpoOptions o;
  o.env.task = "goal_maze";
  o.env.observation = envs::maze::ObservationMode::kSymbolic;
  o.num_envs = 16;
  o.env_threads = 1;
  o.rollout = 32;
  o.bptt = 16;
  o.epochs = 4;
  o.minibatches = 4;
  o.hidden = 64;
  o.symbolic.channels({16, 32}).out_dim(64);
  o.lr = 5e-4;
  o.gamma = 0.97;
  return o;
}

namespace {
void need(bool ok, const std::string& where, const std::string& key, const std::string& expected,
          const std::string& found) {
  if (!ok) fail_input(where, key, expected, found);
}
std::string num(double x) {
  std::string s = std::to_string(x);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}
}  // namespace

void validate(const PpoOptions& o, const std::string& w) {
  need(o.env.observation != envs::maze::ObservationMode::kRgbSymbolic, w, "env.observation",
       "'rgb' or 'symbolic' (the field the PPO agent sees)", std::string("'") + core::enum_name(o.env.observation) + "'");
  need(o.num_envs >= 1, w, "num_envs", "an integer >= 1", std::to_string(o.num_envs));
  need(o.env_threads >= 1, w, "env_threads", "an integer >= 1", std::to_string(o.env_threads));
  need(o.rollout >= 1, w, "rollout", "an integer >= 1", std::to_string(o.rollout));
  need(o.bptt >= 1 && o.rollout % o.bptt == 0, w, "bptt", "a divisor of rollout (" + std::to_string(o.rollout) + ")",
       std::to_string(o.bptt));
  const int64_t chunks = static_cast<int64_t>(o.rollout / std::max(1, o.bptt)) * o.num_envs;
  need(o.minibatches >= 1 && o.minibatches <= chunks, w, "minibatches",
       "an integer in [1, " + std::to_string(chunks) + "] (chunks per rollout = rollout / bptt * num_envs)",
       std::to_string(o.minibatches));
  need(o.epochs >= 1, w, "epochs", "an integer >= 1", std::to_string(o.epochs));
  need(o.lr > 0 && std::isfinite(o.lr), w, "lr", "a positive number", num(o.lr));
  need(o.adam_eps > 0, w, "adam_eps", "a positive number", num(o.adam_eps));
  need(o.gamma > 0 && o.gamma <= 1, w, "gamma", "a number in (0, 1]", num(o.gamma));
  need(o.lambda >= 0 && o.lambda <= 1, w, "lambda", "a number in [0, 1]", num(o.lambda));
  need(o.clip > 0 && o.clip < 1, w, "clip", "a number in (0, 1)", num(o.clip));
  need(o.value_coef >= 0, w, "value_coef", "a number >= 0", num(o.value_coef));
  need(o.entropy_coef >= 0, w, "entropy_coef", "a number >= 0", num(o.entropy_coef));
  need(o.max_grad_norm > 0, w, "max_grad_norm", "a positive number", num(o.max_grad_norm));
  need(o.hidden >= 1, w, "hidden", "an integer >= 1", std::to_string(o.hidden));
  need(o.checkpoint_every >= 1, w, "checkpoint_every", "an integer >= 1", std::to_string(o.checkpoint_every));
  core::require_runnable_device(o.device, w, "device");
  plan_levels(o, w);
}

LevelPlan plan_levels(const PpoOptions& o, const std::string& w) {
  LevelPlan p;
  if (o.levels.empty()) {
    need(o.frames_per_level.empty(), w, "frames_per_level", "empty when 'levels' is empty (use total_frames)",
         std::to_string(o.frames_per_level.size()) + " entries");
    need(o.total_frames >= 1, w, "total_frames", "an integer >= 1", std::to_string(o.total_frames));
    double d = o.env.difficulty;
    if (d < 0) d = envs::maze::find_task(o.env.task, w).test_difficulty;
    p.difficulty = {d};
    p.frames = {o.total_frames};
  } else {
    need(o.frames_per_level.size() == o.levels.size(), w, "frames_per_level",
         "one frame budget per level (" + std::to_string(o.levels.size()) + ")",
         std::to_string(o.frames_per_level.size()) + " entries");
    for (size_t i = 0; i < o.levels.size(); ++i)
      need(o.frames_per_level[i] >= 1, w, "frames_per_level[" + std::to_string(i) + "]", "an integer >= 1",
           std::to_string(o.frames_per_level[i]));
    p.difficulty = o.levels;
    p.frames = o.frames_per_level;
  }
  const auto& task = envs::maze::find_task(o.env.task, w);
  for (size_t i = 0; i < p.difficulty.size(); ++i)
    envs::maze::check_difficulty(task, p.difficulty[i], w + (o.levels.empty() ? std::string(" (env.difficulty)")
                                                                             : " (levels[" + std::to_string(i) + "])"));
  return p;
}

}  // namespace cec::rl
