// The shortest-path oracle (envs/maze/oracle.h): its distance field against distances worked out
// by hand and against a forward BFS from every cell written here, and its action choice against
// the targets that BFS gives. That the oracle solves every task within the horizon is in
// test_maze_env.cpp.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <deque>
#include <set>

#include "cec/core/rng.h"
#include "envs/maze/maze_env.h"
#include "maze_options.h"
#include "envs/maze/oracle.h"

using namespace cec::envs::maze;

using cec::envs::maze::test::maze_options;

namespace {

// May the agent pass from cell a to its neighbour b? Written from the task rules: walls, closed
// doors and void block; on platforms (kSky) only level or downward moves are allowed.
bool may_pass(const World& w, int ax, int ay, int bx, int by) {
  const auto walkable = [&](int x, int y) {
    const char c = w.grid.at(x, y);
    return c == ' ' || c == 'P' || c == 'G' || c == 'D';
  };
  if (!walkable(ax, ay) || !walkable(bx, by)) return false;
  if (w.kind != WorldKind::kSky) return true;
  const auto h = [&](int x, int y) { return w.height[static_cast<size_t>(y) * w.grid.width + x]; };
  return h(bx, by) <= h(ax, ay);
}

// Steps from (x0, y0) to the goal by a forward BFS on the directed moves, -1 when unreachable.
int forward_steps(const World& w, int x0, int y0) {
  const int W = w.grid.width, H = w.grid.height;
  std::vector<int> d(static_cast<size_t>(W) * H, -1);
  std::deque<std::array<int, 2>> q{{x0, y0}};
  d[y0 * W + x0] = 0;
  while (!q.empty()) {
    const auto [x, y] = q.front();
    q.pop_front();
    if (x == w.goal_x && y == w.goal_y) return d[y * W + x];
    for (const auto& [nx, ny] : {std::array<int, 2>{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}}) {
      if (nx < 0 || ny < 0 || nx >= W || ny >= H || d[ny * W + nx] >= 0 || !may_pass(w, x, y, nx, ny)) continue;
      d[ny * W + nx] = d[y * W + x] + 1;
      q.push_back({nx, ny});
    }
  }
  return -1;
}

}  // namespace

TEST_CASE("oracle: distance field of hand-made scenes, worked out by hand", "[oracle]") {
  World w;
  w.kind = WorldKind::kGrid;
  w.grid = TextGrid::parse("******\n*G   *\n***X**\n*    *\n******\n");
  w.goal_x = 1, w.goal_y = 1;
  auto at = [&](const std::vector<int>& d, int x, int y) { return d[static_cast<size_t>(y) * 6 + x]; };
  auto d = goal_distances(w);
  REQUIRE(d.size() == 30u);
  CHECK(at(d, 1, 1) == 0);
  CHECK(at(d, 2, 1) == 1);
  CHECK(at(d, 4, 1) == 3);
  CHECK(at(d, 3, 2) == -1);  // the closed door
  CHECK(at(d, 1, 3) == -1);  // behind it
  CHECK(at(d, 0, 0) == -1);  // wall
  // Opened, the door joins the lower corridor: (3,1) 2, door 3, (3,3) 4, then 5, 6 to the left.
  w.grid.at(3, 2) = kDoor;
  d = goal_distances(w);
  CHECK(at(d, 3, 2) == 3);
  CHECK(at(d, 3, 3) == 4);
  CHECK(at(d, 4, 3) == 5);
  CHECK(at(d, 2, 3) == 5);
  CHECK(at(d, 1, 3) == 6);
  // No goal: nothing is reachable.
  w.goal_x = w.goal_y = -1;
  for (int v : goal_distances(w)) CHECK(v == -1);

  // Platforms: the goal at the bottom of a staircase is reached from above, never from below.
  World sky;
  sky.kind = WorldKind::kSky;
  sky.grid = TextGrid::parse("G  P\n");
  sky.height = {0, 1, 2, 3};
  sky.goal_x = 0, sky.goal_y = 0;
  CHECK(goal_distances(sky) == std::vector<int>{0, 1, 2, 3});
  sky.height = {3, 2, 1, 0};
  CHECK(goal_distances(sky) == std::vector<int>{0, -1, -1, -1});
  sky.height = {1, 1, 2, 1};  // level moves count; the last cell is below its neighbour
  CHECK(goal_distances(sky) == std::vector<int>{0, 1, 2, -1});
}

TEST_CASE("oracle: distances equal a forward BFS from every cell, on every grid task", "[oracle]") {
  for (const std::string task : {"goal_maze", "obstructed_goal_maze", "irreversible_path"}) {
    for (double diff : paper_difficulties(task)) {
      const TaskDef& def = find_task(task, "test");
      for (uint64_t seed : {0u, 7u}) {
        const World w = make_world(def, diff, seed);
        INFO(task << " d=" << diff << " seed " << seed << "\n" << w.grid.str());
        const auto d = goal_distances(w);
        int reachable = 0;
        for (int y = 0; y < w.grid.height; ++y)
          for (int x = 0; x < w.grid.width; ++x) {
            const int expected = w.grid.open(x, y) ? forward_steps(w, x, y) : -1;
            INFO("cell " << x << "," << y);
            REQUIRE(d[static_cast<size_t>(y) * w.grid.width + x] == expected);
            reachable += expected >= 0;
          }
        CHECK(reachable > 1);
        const int sx = static_cast<int>(std::floor(w.spawn.x)), sy = static_cast<int>(std::floor(w.spawn.y));
        CHECK(d[static_cast<size_t>(sy) * w.grid.width + sx] > 0);
      }
    }
  }
  // The watermaze has no goal cell (its goal is the hidden platform).
  const World arena = make_world(find_task("watermaze", "test"), 300, 1);
  for (int v : goal_distances(arena)) CHECK(v == -1);
}

TEST_CASE("oracle: act turns towards, or walks to, a neighbour one BFS step closer", "[oracle]") {
  const double small = kLookSmallDeg, large = kLookLargeDeg;
  cec::core::Rng rng(4);
  for (const std::string task : {"goal_maze", "obstructed_goal_maze", "irreversible_path", "watermaze"}) {
    MazeEnv env(maze_options(task, -1), "test");
    const auto& names = action_set(env.task().kind).names;
    Oracle oracle;  // one oracle across episodes: its cached distance field must follow the resets
    for (uint64_t seed = 0; seed < 3; ++seed) {
      env.reset({seed});
      const World& w = env.world();
      for (int trial = 0; trial < 40; ++trial) {
        // Targets: the platform's centre, or the centres of the open neighbours one step closer.
        std::vector<std::array<double, 2>> targets;
        Pose p;
        if (w.kind == WorldKind::kArena) {
          const double a = rng.uniform() * 2 * M_PI, r = rng.uniform() * 6;
          p = {w.arena_cx + r * std::cos(a), w.arena_cy + r * std::sin(a), 0, 0};
          targets.push_back({w.platform_x, w.platform_y});
        } else {
          const int x = static_cast<int>(rng.uniform_int(0, w.grid.width - 1));
          const int y = static_cast<int>(rng.uniform_int(0, w.grid.height - 1));
          const int here = w.grid.open(x, y) ? forward_steps(w, x, y) : -1;
          if (here <= 0) continue;
          for (const auto& [nx, ny] : {std::array<int, 2>{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}})
            if (may_pass(w, x, y, nx, ny) && forward_steps(w, nx, ny) == here - 1) targets.push_back({nx + 0.5, ny + 0.5});
          REQUIRE_FALSE(targets.empty());
          p = {x + 0.5, y + 0.5, 0, 0};
        }
        p.heading = rng.uniform() * 2 * M_PI - M_PI;
        env.set_pose(p);
        // The steering rule: turn in place when far off, turn while walking when a little off.
        std::set<std::string> allowed;
        for (const auto& t : targets) {
          const double err = std::remainder(std::atan2(t[1] - p.y, t[0] - p.x) - p.heading, 2 * M_PI);
          const double deg = std::abs(err) * 180 / M_PI;
          const std::string side = err > 0 ? "right" : "left";
          if (w.kind == WorldKind::kArena && deg > 2 * large) allowed.insert("look_" + side + "_large");
          else if (w.kind == WorldKind::kArena && deg > large / 2 + small) allowed.insert("forward_look_" + side + "_large");
          else if (w.kind != WorldKind::kArena && deg > 2 * small) allowed.insert("look_" + side);
          else if (deg > small / 2) allowed.insert("forward_look_" + side);
          else allowed.insert("forward");
        }
        const int64_t a = oracle.act(env);
        REQUIRE(a >= 0);
        REQUIRE(a < static_cast<int64_t>(names.size()));
        INFO(task << " seed " << seed << " pose " << p.x << "," << p.y << " heading " << p.heading);
        CHECK(allowed.count(names[a]) == 1);
      }
    }
  }
}

TEST_CASE("oracle: facing the next cell it walks forward, facing away it turns in place", "[oracle]") {
  MazeEnv env(maze_options("goal_maze", 1), "test");
  env.reset({3});
  const World& w = env.world();
  // A cell two steps from the goal with exactly one neighbour one step away.
  int cx = -1, cy = -1, nx = -1, ny = -1;
  for (int y = 0; y < w.grid.height && cx < 0; ++y)
    for (int x = 0; x < w.grid.width && cx < 0; ++x) {
      if (!w.grid.open(x, y) || forward_steps(w, x, y) != 2) continue;
      int closer = 0, ax1 = -1, ay1 = -1;
      for (const auto& [ax, ay] : {std::array<int, 2>{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}})
        if (w.grid.open(ax, ay) && forward_steps(w, ax, ay) == 1) ++closer, ax1 = ax, ay1 = ay;
      if (closer == 1) cx = x, cy = y, nx = ax1, ny = ay1;
    }
  REQUIRE(cx >= 0);
  Oracle oracle;
  const auto& names = action_set(TaskKind::kGoalMaze).names;
  const double toward = std::atan2(ny - cy, nx - cx);
  env.set_pose({cx + 0.5, cy + 0.5, toward, 0});
  CHECK(names[oracle.act(env)] == "forward");
  env.set_pose({cx + 0.5, cy + 0.5, toward + M_PI / 2, 0});  // target on the left
  CHECK(names[oracle.act(env)] == "look_left");
  env.set_pose({cx + 0.5, cy + 0.5, toward - 0.3, 0});  // 17 degrees to the right
  CHECK(names[oracle.act(env)] == "forward_look_right");
}
