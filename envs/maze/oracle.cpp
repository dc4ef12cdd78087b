// Shortest-path oracle: a BFS distance field and a steering rule on top of it.
#include "envs/maze/oracle.h"

#include <array>
#include <cmath>
#include <deque>

namespace cec::envs::maze {

std::vector<int> distances_to(const World& w, const std::vector<int>& targets) {
  const TextGrid& g = w.grid;
  std::vector<int> dist(static_cast<size_t>(g.width) * g.height, -1);
  std::deque<int> q;
  for (int t : targets) {
    if (t < 0 || t >= static_cast<int>(dist.size()) || dist[t] == 0) continue;
    dist[t] = 0;
    q.push_back(t);
  }
  while (!q.empty()) {
    const int c = q.front();
    q.pop_front();
    const int x = c % g.width, y = c / g.width;
    for (auto [dx, dy] : {std::array<int, 2>{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int nx = x + dx, ny = y + dy;
      // Backwards search: a neighbour n reaches c when the agent may pass from n into c.
      if (!g.inside(nx, ny) || dist[ny * g.width + nx] >= 0 || !g.open(nx, ny) || !w.passable(nx, ny, x, y)) continue;
      dist[ny * g.width + nx] = dist[c] + 1;
      q.push_back(ny * g.width + nx);
    }
  }
  return dist;
}

std::vector<int> goal_distances(const World& w) {
  if (w.goal_x < 0) return std::vector<int>(static_cast<size_t>(w.grid.width) * w.grid.height, -1);
  return distances_to(w, {w.goal_y * w.grid.width + w.goal_x});
}

namespace {

// Turn in place when far off, turn while walking when a little off, else walk straight.
int64_t steer_to(const MazeEnv& env, double tx, double ty) {
  const Pose& p = env.pose();
  const double err = std::remainder(std::atan2(ty - p.y, tx - p.x) - p.heading, 2 * M_PI);
  const double deg = std::abs(err) * 180.0 / M_PI;
  const bool right = err > 0;
  const auto& names = action_set(env.task().kind).names;
  auto index = [&](const char* name) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int64_t>(i);
    return int64_t{0};
  };
  if (env.task().kind == TaskKind::kWatermaze) {
    if (deg > 2 * kLookLargeDeg) return index(right ? "look_right_large" : "look_left_large");
    if (deg > kLookLargeDeg / 2 + kLookSmallDeg) return index(right ? "forward_look_right_large" : "forward_look_left_large");
  } else if (deg > 2 * kLookSmallDeg) {
    return index(right ? "look_right" : "look_left");
  }
  if (deg > kLookSmallDeg / 2) return index(right ? "forward_look_right" : "forward_look_left");
  return index("forward");
}

}  // namespace

int64_t steer_down(const MazeEnv& env, const std::vector<int>& dist, const World* plan) {
  const World& w = plan ? *plan : env.world();
  const Pose& p = env.pose();
  const TextGrid& g = w.grid;
  const int cx = static_cast<int>(std::floor(p.x)), cy = static_cast<int>(std::floor(p.y));
  int bx = cx, by = cy, best = g.inside(cx, cy) ? dist[cy * g.width + cx] : -1;
  for (auto [dx, dy] : {std::array<int, 2>{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
    const int nx = cx + dx, ny = cy + dy;
    if (!g.inside(nx, ny) || !w.passable(cx, cy, nx, ny)) continue;
    const int d = dist[ny * g.width + nx];
    if (d >= 0 && (best < 0 || d < best)) best = d, bx = nx, by = ny;
  }
  return steer_to(env, bx + 0.5, by + 0.5);
}

int64_t Oracle::act(const MazeEnv& env) {
  const World& w = env.world();
  if (w.kind == WorldKind::kArena) return steer_to(env, w.platform_x, w.platform_y);
  if (cached_env_ != &env || cached_episode_ != env.episode_id()) {
    dist_ = goal_distances(w);
    cached_env_ = &env;
    cached_episode_ = env.episode_id();
  }
  return steer_down(env, dist_);
}

}  // namespace cec::envs::maze
