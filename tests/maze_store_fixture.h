// A hand-made goal-maze episode store for tests that train on recorded episodes.
#pragma once
#include <torch/torch.h>

#include <string>

#include "cec/io/episode_store.h"

namespace cec::test {

// 12 goal-maze episodes at 2 rooms, symbolic planes [4, 9, 9]; the action is a function of the
// observation, the last step of every other episode is rewarded.
inline void write_maze_store(const std::string& path) {
  io::EpisodeWriterOptions o;
  o.fsync = false;
  io::EpisodeWriter w(path, o);
  torch::manual_seed(5);
  for (int e = 0; e < 12; ++e) {
    const int64_t T = 5 + e % 4;
    io::Episode ep;
    ep.info.task = "goal_maze";
    ep.info.difficulty = 2;
    ep.info.stage_update = e;
    ep.obs["symbolic"] = torch::randint(0, 2, {T, 4, 9, 9}, torch::kUInt8);
    ep.actions = ep.obs["symbolic"].select(1, 0).sum({1, 2}).remainder(7).to(torch::kInt64);
    ep.rewards = torch::zeros({T}, torch::kFloat32);
    if (e % 2 == 0) ep.rewards[T - 1] = 10.0f;
    ep.info.episode_return = ep.rewards.sum().item<double>();
    ep.info.success = e % 2 == 0;
    ep.dones = torch::zeros({T}, torch::kBool);
    ep.dones[T - 1] = true;
    w.append(ep);
  }
  w.close();
}

}  // namespace cec::test
