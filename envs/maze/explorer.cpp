// The exploring demonstrator: optimistic planning on what it has seen (unseen cells assumed open),
// towards the nearest unseen cell until the goal has been seen, then towards the goal.
#include "envs/maze/explorer.h"

#include <cmath>

#include "cec/core/error.h"
#include "envs/maze/oracle.h"

namespace cec::envs::maze {

void Explorer::forget() {
  env_ = nullptr;
  world_ = -1;
  known_.clear();
  goal_known_ = false;
}

int64_t Explorer::act(const MazeEnv& env) {
  const World& w = env.world();
  check(w.kind != WorldKind::kArena, "Explorer: grid tasks only (the watermaze has no cells to explore)");
  const TextGrid& g = w.grid;
  if (env_ != &env || world_ != env.world_id()) {
    env_ = &env;
    world_ = env.world_id();
    known_.assign(static_cast<size_t>(g.width) * g.height, 0);
    goal_known_ = false;
  }
  // What the camera sees from here: the same geometry as the occluded symbolic view.
  const auto& o = env.options();
  if (renderer_h_ != o.height || renderer_w_ != o.width) {
    renderer_ = Renderer(o.height, o.width);
    renderer_h_ = o.height, renderer_w_ = o.width;
  }
  renderer_.visible_cells(w, env.pose(), visible_);
  for (size_t i = 0; i < known_.size(); ++i) known_[i] |= visible_[i];
  const int goal = w.goal_y * g.width + w.goal_x;
  if (w.goal_x >= 0 && known_[static_cast<size_t>(goal)]) goal_known_ = true;
  // The belief it plans on: the world as seen, every unseen cell open (optimism), no goal unseen.
  belief_ = w;
  std::vector<int> unseen;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const size_t i = static_cast<size_t>(y) * g.width + x;
      if (known_[i]) continue;
      belief_.grid.at(x, y) = ' ';
      if (!belief_.height.empty()) belief_.height[i] = 0;
      unseen.push_back(static_cast<int>(i));
    }
  if (goal_known_) return steer_down(env, distances_to(belief_, {goal}), &belief_);
  if (unseen.empty()) return steer_down(env, goal_distances(w), &belief_);  // all seen, goal not: cannot happen
  return steer_down(env, distances_to(belief_, unseen), &belief_);
}

}  // namespace cec::envs::maze
