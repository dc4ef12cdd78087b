// A shortest-path expert for every maze task: BFS distances to the goal over the grid (directed
// for the step-down platforms) or the straight line to the hidden platform (watermaze), turned into
// the task's discrete actions. It sees the true layout, so it serves tests and as an expert.
#pragma once
#include <cstdint>
#include <vector>

#include "envs/maze/maze_env.h"

namespace cec::envs::maze {

// Steps to the goal from every cell (-1 where the goal cannot be reached), moving between
// 4-neighbours the agent may pass (World::passable).
std::vector<int> goal_distances(const World& world);

class Oracle {
 public:
  // The next action for the env's current state.
  int64_t act(const MazeEnv& env);

 private:
  int64_t cached_episode_ = -1;
  const MazeEnv* cached_env_ = nullptr;
  std::vector<int> dist_;
};

}  // namespace cec::envs::maze
