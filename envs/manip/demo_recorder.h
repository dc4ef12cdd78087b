// Records one scripted demonstration as RoboMimic stores it: per step the observation before the
// action, the action, sparse reward, done flag and the flattened simulator state.
#pragma once
#include <string>
#include <vector>

#include "envs/manip/demonstrator.h"
#include "envs/manip/manip_env.h"

namespace cec::envs::manip {

struct DemoRecord {
  std::string operator_name, skill;
  std::vector<Action> actions;               // N
  std::vector<double> rewards;               // N: 1 at the step that solves the task
  std::vector<int> dones;                    // N: 1 at the last step
  std::vector<std::vector<double>> states;   // N states before each action
  std::vector<ManipObs> obs;                 // N + 1: obs[t] before action t, obs[N] after the last
  bool success = false;
  int regrasps = 0;
  size_t size() const { return actions.size(); }
};

// One attempt of `op` from a fresh env.reset(rng); ends at the first success or after `max_steps`
// control steps (then success is false). Images are recorded when the env renders cameras.
DemoRecord record_demo(ManipEnv& env, const OperatorProfile& op, core::Rng& rng, int max_steps);

}  // namespace cec::envs::manip
