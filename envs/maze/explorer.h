// A demonstrator for partially observed mazes that acts only on what it has seen: the cells its
// ego camera has shown it (the occluded view's geometry, Renderer::visible_cells), planning
// optimistically (a cell it has not seen is assumed open). Until the goal has been in view it
// walks towards the nearest cell it has not seen; then it takes the shortest path to the goal over
// that belief, re-planning as walls come into view. It remembers what it has seen and the goal
// across the episodes of one world
// (MazeEnv::world_id, MazeEnvOptions::world_episodes), so on a repeated world its later episodes
// go straight to the goal: behaviour that a policy with memory across episodes can learn from its
// own observations, and one without cannot (the positive control, docs/science.md).
#pragma once
#include <cstdint>
#include <vector>

#include "envs/maze/maze_env.h"
#include "envs/maze/renderer.h"

namespace cec::envs::maze {

class Explorer {
 public:
  // The next action for the env's current state. Grid tasks only (goal maze, obstructed goal
  // maze, irreversible path); throws cec::Error on the watermaze arena.
  int64_t act(const MazeEnv& env);
  // Whether the goal has been seen in the current world (before the action act() returns).
  bool goal_known() const { return goal_known_; }
  // Forgets everything (a new world is detected by itself; this is for reuse across envs).
  void forget();

 private:
  const MazeEnv* env_ = nullptr;
  int64_t world_ = -1;
  std::vector<uint8_t> known_;    // cells seen so far in this world
  std::vector<uint8_t> visible_;  // scratch: the cells in view now
  World belief_;                  // scratch: the world as seen, unseen cells open
  bool goal_known_ = false;
  Renderer renderer_{1, 1};
  int renderer_h_ = 0, renderer_w_ = 0;
};

}  // namespace cec::envs::maze
