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
// Steps to the nearest of `targets` (cell indices y * width + x) from every cell, likewise.
std::vector<int> distances_to(const World& world, const std::vector<int>& targets);
// The action that steers the agent towards the passable 4-neighbour of its cell with the smallest
// distance in `dist` (its own cell's centre when none is smaller): turn in place when far off,
// turn while walking when a little off, else walk straight. Grid worlds only. `plan` (default: the
// env's world) is the world the neighbours' passability is read from (a belief of the maze).
int64_t steer_down(const MazeEnv& env, const std::vector<int>& dist, const World* plan = nullptr);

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
