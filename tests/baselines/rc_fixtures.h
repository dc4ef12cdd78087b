// Toy maze-like trajectories shared by the DT and AT tests: a [3, 3, 3] symbolic view whose plane a
// is all ones when the demonstrated action is a (so the action is a function of the observation),
// plus one random cell elsewhere so that states differ.
#pragma once
#include <torch/torch.h>

#include <vector>

#include "cec/baselines/rc/rc_model.h"
#include "cec/baselines/trajectory.h"
#include "cec/core/rng.h"

namespace cec::test {

inline const char* kToyKey = "sym";

// `m` (DT's or AT's model, whose tokens it keeps) made tiny: the toy [3, 3, 3] view (raw planes),
// 3 actions, 16 wide, 2 layers, no dropout; the sequence capacity is the caller's.
inline baselines::rc::RcModelOptions tiny_rc_model(baselines::rc::RcModelOptions m, int64_t max_ep_len,
                                                   int64_t n_positions) {
  m.observations = {core::ObsSpec{kToyKey, {3, 3, 3}, core::DType::kUInt8}};
  m.encoder = models::EncoderKind::kSymbolic;
  m.symbolic.view(cec::models::PlaneView::kRaw).channels({4});
  m.n_actions = 3;
  m.width = 16;
  m.layers = 2;
  m.heads = 2;
  m.dropout = 0.0;
  m.max_ep_len = max_ep_len;
  m.n_positions = n_positions;
  return m;
}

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
