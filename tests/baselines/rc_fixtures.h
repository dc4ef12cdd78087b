// Toy maze-like trajectories shared by the DT and AT tests: a [3, 3, 3] symbolic view whose plane a
// is all ones when the demonstrated action is a (so the action is a function of the observation),
// plus one random cell elsewhere so that states differ.
#pragma once
#include <torch/torch.h>

#include <vector>

#include "cec/baselines/trajectory.h"
#include "cec/core/rng.h"

namespace cec::test {

inline const char* kToyKey = "sym";

inline torch::Tensor toy_obs(const torch::Tensor& actions_t, core::Rng& rng) {
  const int64_t T = actions_t.size(0);
  auto obs = torch::zeros({T, 3, 3, 3}, torch::kByte);
  for (int64_t t = 0; t < T; ++t) {
    obs[t][actions_t[t].item<int64_t>()].fill_(1);
    obs[t][rng.uniform_int(0, 2)][rng.uniform_int(0, 2)][rng.uniform_int(0, 2)] = 2;
  }
  return obs;
}

// A trajectory with the given per-step rewards, random actions in {0, 1, 2}, done at the last step.
inline baselines::Trajectory make_traj(const std::vector<float>& rewards, core::Rng& rng, int64_t level = 0) {
  const int64_t T = static_cast<int64_t>(rewards.size());
  baselines::Trajectory tr;
  tr.actions = torch::empty({T}, torch::kLong);
  for (int64_t t = 0; t < T; ++t) tr.actions[t] = rng.uniform_int(0, 2);
  tr.obs[kToyKey] = toy_obs(tr.actions, rng);
  tr.rewards = torch::tensor(rewards, torch::kFloat);
  tr.dones = torch::zeros({T});
  tr.dones[T - 1] = 1;
  tr.level = level;
  tr.source = "toy";
  return tr;
}

}  // namespace cec::test
