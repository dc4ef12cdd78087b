// Worlds kept across episodes (MazeEnvOptions::world_episodes) and the exploring demonstrator
// (envs/maze/explorer.h): it acts only on what it has seen (two worlds that differ only in an
// unseen goal get the same actions until the goal is seen), it finds the goal, and on a kept world
// it knows the goal from the first step and its later episodes succeed no slower than the first,
// close to the shortest-path oracle's.
#include <catch2/catch.hpp>

#include "cec/core/error.h"
#include "envs/maze/explorer.h"
#include "envs/maze/maze_env.h"
#include "envs/maze/oracle.h"
#include "envs/maze/renderer.h"
#include "maze_options.h"

using namespace cec::envs::maze;
using cec::envs::maze::test::maze_options;

namespace explorer_test {

MazeEnvOptions occluded_maze(int world_episodes, int horizon = 400) {
  MazeEnvOptions o = maze_options("goal_maze", 4);
  o.symbolic_view = cec::envs::maze::SymbolicView::kOccluded;
  o.horizon = horizon;
  o.world_episodes = world_episodes;
  return o;
}

bool same_world(const World& a, const World& b) {
  return a.grid.entities == b.grid.entities && a.goal_x == b.goal_x && a.goal_y == b.goal_y &&
         a.spawn.x == b.spawn.x && a.spawn.y == b.spawn.y && a.spawn.heading == b.spawn.heading;
}

cec::envs::EpisodeConfig seeded(uint64_t seed) {
  cec::envs::EpisodeConfig c;
  c.seed = seed;
  return c;
}

// Plays one episode with the explorer; returns its actions (and whether it succeeded).
std::vector<int64_t> play(MazeEnv& env, Explorer& explorer, bool* success = nullptr) {
  std::vector<int64_t> actions;
  for (;;) {
    const int64_t a = explorer.act(env);
    actions.push_back(a);
    const auto r = env.step(a);
    if (r.done) {
      if (success) *success = r.success;
      return actions;
    }
  }
}

}  // namespace explorer_test

using namespace explorer_test;

TEST_CASE("world_episodes: a world kept for n resets, for the env's life, or drawn every reset", "[maze]") {
  const TaskDef& task = find_task("goal_maze", "test");
  SECTION("n = 3: resets 0-2 share the first seed's world, reset 3 draws from its own seed") {
    MazeEnv env(occluded_maze(3), "test");
    for (uint64_t k = 0; k < 7; ++k) {
      env.reset(seeded(100 + k));
      const uint64_t first = 100 + (k / 3) * 3;
      CHECK(same_world(env.world(), make_world(task, 4, first)));
      CHECK(env.world_id() == static_cast<int64_t>(k / 3));
      CHECK(env.world_episode() == static_cast<int64_t>(k % 3));
      CHECK(env.pose().x == env.world().spawn.x);
      env.step(0);  // moving does not change the kept world
    }
    CHECK_FALSE(same_world(make_world(task, 4, 100), make_world(task, 4, 103)));
  }
  SECTION("0: one world for the env's life, until the difficulty changes") {
    MazeEnv env(occluded_maze(0), "test");
    for (uint64_t k = 0; k < 5; ++k) {
      env.reset(seeded(7 + k));
      CHECK(same_world(env.world(), make_world(task, 4, 7)));
    }
    cec::envs::EpisodeConfig harder = seeded(50);
    harder.difficulty = 3;
    env.reset(harder);
    CHECK(same_world(env.world(), make_world(task, 3, 50)));
    CHECK(env.world_id() == 1);
  }
  SECTION("1 (the default): every reset its own world") {
    MazeEnv env(maze_options("goal_maze", 4), "test");
    for (uint64_t k = 0; k < 4; ++k) {
      env.reset(seeded(20 + k));
      CHECK(same_world(env.world(), make_world(task, 4, 20 + k)));
      CHECK(env.world_id() == static_cast<int64_t>(k));
    }
  }
  MazeEnvOptions bad = occluded_maze(-1);
  CHECK_THROWS_WITH(MazeEnv(bad, "cfg.yaml"), Catch::Contains("cfg.yaml") && Catch::Contains("world_episodes") &&
                                                  Catch::Contains("-1"));
}

TEST_CASE("explorer: the same actions for two worlds that differ only in a goal it has not seen", "[maze]") {
  int compared = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    MazeEnv a(occluded_maze(1), "test"), b(occluded_maze(1), "test");
    a.reset(seeded(seed));
    b.reset(seeded(seed));
    // Move b's goal to the open cell farthest from a's goal that neither spawn view shows.
    World moved = a.world();
    Renderer cam(72, 96);
    std::vector<uint8_t> seen;
    cam.visible_cells(moved, moved.spawn, seen);
    const auto dist = goal_distances(moved);
    int best = -1, bx = -1, by = -1;
    for (int y = 0; y < moved.grid.height; ++y)
      for (int x = 0; x < moved.grid.width; ++x) {
        const int d = dist[y * moved.grid.width + x];
        if (d > best && !seen[y * moved.grid.width + x]) best = d, bx = x, by = y;
      }
    if (seen[moved.goal_y * moved.grid.width + moved.goal_x] || bx < 0) continue;  // goal in view at once
    moved.goal_x = bx, moved.goal_y = by;
    b.set_world(moved);
    Explorer ea, eb;
    int steps = 0;
    while (!a.done() && !b.done()) {
      const int64_t xa = ea.act(a), xb = eb.act(b);
      if (ea.goal_known() || eb.goal_known()) break;  // from here on they may differ
      REQUIRE(xa == xb);
      a.step(xa);
      b.step(xb);
      ++steps;
    }
    CHECK(steps > 0);
    ++compared;
  }
  CHECK(compared >= 6);
}

TEST_CASE("explorer: finds the goal, then on the kept world goes to it from the first step", "[maze]") {
  int successes = 0, shorter = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    MazeEnv env(occluded_maze(0), "test");
    Explorer explorer;
    env.reset(seeded(seed));
    bool first_ok = false;
    const auto first = play(env, explorer, &first_ok);
    if (!first_ok) continue;
    ++successes;
    env.reset(seeded(seed + 1000));  // the kept world: the seed is not used
    REQUIRE(env.world_episode() == 1);
    std::vector<int64_t> second;
    bool second_ok = false;
    for (;;) {
      const int64_t a = explorer.act(env);
      REQUIRE(explorer.goal_known());
      second.push_back(a);
      const auto r = env.step(a);
      if (r.done) {
        second_ok = r.success;
        break;
      }
    }
    CHECK(second_ok);
    CHECK(second.size() <= first.size());
    shorter += second.size() < first.size();
    // The oracle, knowing the whole maze, needs no fewer steps (minus the steering's slack).
    MazeEnv fresh(occluded_maze(1), "test");
    fresh.reset(seeded(seed));
    Oracle oracle;
    size_t oracle_steps = 0;
    while (!fresh.done()) fresh.step(oracle.act(fresh)), ++oracle_steps;
    CHECK(second.size() + 4 >= oracle_steps);
    CHECK(second.size() <= 2 * oracle_steps + 10);
    // A new world: it has to explore again.
    MazeEnv other(occluded_maze(1), "test");
    other.reset(seeded(seed + 77));
    explorer.act(other);
    Renderer cam(72, 96);
    std::vector<uint8_t> seen;
    cam.visible_cells(other.world(), other.pose(), seen);
    CHECK(explorer.goal_known() == static_cast<bool>(seen[other.world().goal_y * other.world().grid.width + other.world().goal_x]));
  }
  CHECK(successes >= 9);  // 400 steps are plenty for 4 rooms
  CHECK(shorter >= 5);    // exploring costs steps the second episode saves
  MazeEnv arena(maze_options("watermaze", 150), "test");
  arena.reset(seeded(1));
  Explorer e;
  CHECK_THROWS_AS(e.act(arena), cec::Error);
}
