// The one-step toy task shared by the BCQ, BCQ-GMM and CQL tests: x ~ U[-1, 1], actions ~ U[-1, 1],
// reward 1 only for actions within 0.2 of +0.5, done 1 everywhere (next_obs = obs).
#pragma once
#include <torch/torch.h>

#include <vector>

#include "cec/baselines/algorithm.h"
#include "cec/baselines/trajectory.h"
#include "cec/core/rng.h"

namespace cec::test {

inline std::vector<baselines::Trajectory> one_step_bandit(uint64_t seed) {
  core::Rng rng(seed);
  const int64_t n = 300;
  baselines::Trajectory t;
  t.obs["x"] = torch::rand({n, 1}, baselines::torch_generator(rng)) * 2 - 1;
  t.next_obs["x"] = t.obs["x"].clone();
  t.actions = torch::rand({n, 1}, baselines::torch_generator(rng)) * 2 - 1;
  t.rewards = ((t.actions.squeeze(1) - 0.5).abs() < 0.2).to(torch::kFloat32);
  t.dones = torch::ones({n});
  return {t};
}

}  // namespace cec::test
