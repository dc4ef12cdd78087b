// The tiny PPO settings of the rl tests: goal maze level 2, symbolic view, 4 envs x 16 steps per
// update, 8 updates (512 frames), a checkpoint every 2 updates.
#pragma once
#include "cec/rl/ppo_learner.h"

namespace cec::test {

inline cec::rl::PpoOptions tiny_ppo_options() {
  cec::rl::PpoOptions o;
  o.env.task = "goal_maze";
  o.env.difficulty = 2;
  o.env.observation = cec::envs::maze::ObservationMode::kSymbolic;
  o.env.horizon = 25;
  o.num_envs = 4;
  o.rollout = 16;
  o.bptt = 8;
  o.epochs = 2;
  o.minibatches = 2;
  o.hidden = 32;
  o.symbolic.channels({8, 8}).out_dim(32);
  o.total_frames = 4 * 16 * 8;
  o.checkpoint_every = 2;
  o.seed = 11;
  return o;
}

}  // namespace cec::test
