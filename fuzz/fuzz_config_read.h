// How each command reads its config (shared by fuzz_config and fuzz_overrides).
#pragma once
#include <string>
#include <vector>

#include "cec/baselines/baseline_config.h"
#include "cec/config/train_config_file.h"
#include "cec/core/yaml_bind.h"
#include "cec/eval/eval_run.h"
#include "cec/rl/ppo_options.h"
#include "cec/train/train_config.h"
#include "envs/maze/maze_env.h"

namespace cec::fuzz {

inline constexpr int kConfigKinds = 4;

// kind 0: `cec train` (CEC or a baseline, by `method`), 1: `cec collect ppo`, 2: `cec eval`,
// 3: `cec env --config`.
inline void read_config(int kind, const std::string& file, const std::vector<std::string>& overrides) {
  switch (kind) {
    case 0: {
      const auto any = config::load_any_train_config(file, overrides);
      (void)config::dump(any.cec ? config::to_yaml(*any.cec) : config::to_yaml(*any.baseline));
      break;
    }
    case 1: {
      const auto o = config::load_options<rl::PpoOptions>(file, overrides);
      rl::validate(o, file);
      (void)config::dump(config::to_yaml(o));
      break;
    }
    case 2: {
      const auto c = config::load_options<eval::EvalConfig>(file, overrides);
      eval::validate(c, file);
      (void)config::dump(config::to_yaml(c));
      break;
    }
    default: {
      const auto o = config::load_options<envs::maze::MazeEnvOptions>(file, overrides);
      (void)config::dump(config::to_yaml(o));
      break;
    }
  }
}

}  // namespace cec::fuzz
