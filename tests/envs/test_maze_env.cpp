// Maze tasks as envs: obstructed doors keep a path, irreversible steps, watermaze platform, the
// oracle solving every task and difficulty within the horizon, determinism, errors, wrappers.
#include <catch2/catch.hpp>

#include <cmath>
#include <deque>

#include <yaml-cpp/yaml.h>

#include "cec/core/error.h"
#include "cec/core/rng.h"
#include "cec/core/yaml_bind.h"
#include "envs/maze/maze_env.h"
#include "maze_options.h"
#include "envs/maze/oracle.h"
#include "envs/wrappers.h"

using namespace cec::envs;
using namespace cec::envs::maze;

using cec::envs::maze::test::maze_options;

namespace {

// Independent BFS from (x0, y0) to (x1, y1) where only '*' and 'X' block.
bool reachable(const TextGrid& g, int x0, int y0, int x1, int y1) {
  std::vector<char> seen(g.entities.size(), 0);
  std::deque<int> q{y0 * g.width + x0};
  seen[q.front()] = 1;
  while (!q.empty()) {
    const int c = q.front();
    q.pop_front();
    if (c == y1 * g.width + x1) return true;
    const int x = c % g.width, y = c / g.width;
    const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
    for (auto& n : nb) {
      const char e = g.at(n[0], n[1]);
      if (e == '*' || e == 'X' || seen[n[1] * g.width + n[0]]) continue;
      seen[n[1] * g.width + n[0]] = 1;
      q.push_back(n[1] * g.width + n[0]);
    }
  }
  return false;
}

int cell(double v) { return static_cast<int>(std::floor(v)); }

}  // namespace

TEST_CASE("goal maze: the spawn reaches the goal, in another room") {
  for (int rooms : {5, 10, 15, 20}) {
    MazeEnv env(maze_options("goal_maze", rooms), "test");
    for (uint64_t seed = 0; seed < 5; ++seed) {
      env.reset({seed});
      const World& w = env.world();
      INFO(w.grid.str());
      const int sx = cell(w.spawn.x), sy = cell(w.spawn.y);
      CHECK(w.grid.at(sx, sy) == 'P');
      CHECK(w.grid.at(w.goal_x, w.goal_y) == 'G');
      CHECK(w.grid.var(sx, sy) != w.grid.var(w.goal_x, w.goal_y));
      CHECK(reachable(w.grid, sx, sy, w.goal_x, w.goal_y));
      CHECK(w.grid.count('X') == 0);
    }
  }
}

TEST_CASE("obstructed goal maze: closed doors never cut the last path") {
  int with_closed = 0, total = 0;
  for (int rooms : {5, 10, 15, 20}) {
    MazeEnv env(maze_options("obstructed_goal_maze", rooms), "test");
    for (uint64_t seed = 0; seed < 10; ++seed) {
      env.reset({seed});
      const World& w = env.world();
      INFO(w.grid.str());
      ++total;
      with_closed += w.grid.count('X') > 0;
      CHECK(reachable(w.grid, cell(w.spawn.x), cell(w.spawn.y), w.goal_x, w.goal_y));
    }
  }
  // The mechanism is active: most layouts have closed doors.
  CHECK(with_closed * 2 > total);
}

TEST_CASE("irreversible path: the agent never climbs back nor falls, whatever it does") {
  MazeEnv env(maze_options("irreversible_path", 0.5), "test");
  cec::core::Rng rng(3);
  for (uint64_t seed = 0; seed < 4; ++seed) {
    env.reset({seed});
    const World& w = env.world();
    int level = w.cell_height(cell(env.pose().x), cell(env.pose().y));
    bool moved_down = false;
    for (int t = 0; t < 400 && !env.done(); ++t) {
      env.step(rng.uniform_int(0, 6));
      const int cx = cell(env.pose().x), cy = cell(env.pose().y);
      REQUIRE(w.grid.open(cx, cy));  // never off the platforms
      const int now = w.cell_height(cx, cy);
      REQUIRE(now <= level);
      moved_down |= now < level;
      level = now;
    }
    CHECK(moved_down);
  }
}

TEST_CASE("irreversible path: after stepping down, walking back is blocked") {
  MazeEnv env(maze_options("irreversible_path", 0.3), "test");
  Oracle oracle;
  env.reset({11});
  const int sx = cell(env.pose().x), sy = cell(env.pose().y);
  while (cell(env.pose().x) == sx && cell(env.pose().y) == sy) env.step(oracle.act(env));
  // Face the start platform's centre and walk at it.
  Pose p = env.pose();
  p.heading = std::atan2(sy + 0.5 - p.y, sx + 0.5 - p.x);
  env.set_pose(p);
  const int lx = cell(p.x), ly = cell(p.y);
  for (int t = 0; t < 30; ++t) {
    env.step(0);  // forward
    CHECK(cell(env.pose().x) == lx);
    CHECK(cell(env.pose().y) == ly);
  }
}

TEST_CASE("watermaze: platform within the spawn radius, spawn near the wall facing the centre") {
  for (double radius : {150.0, 300.0, 450.0, 580.0}) {
    MazeEnv env(maze_options("watermaze", radius), "test");
    for (uint64_t seed = 0; seed < 10; ++seed) {
      env.reset({seed});
      const World& w = env.world();
      CHECK(std::hypot(w.platform_x - w.arena_cx, w.platform_y - w.arena_cy) <= radius / 100.0 + 1e-9);
      CHECK(w.platform_half * 200 == Approx(128));
      CHECK(std::hypot(w.spawn.x - w.arena_cx, w.spawn.y - w.arena_cy) == Approx(7.0));
      const double to_centre = std::atan2(w.arena_cy - w.spawn.y, w.arena_cx - w.spawn.x);
      CHECK(std::abs(std::remainder(to_centre - w.spawn.heading, 2 * M_PI)) < 1e-9);
      CHECK(env.spec().action.num_actions == 15);
    }
  }
}

TEST_CASE("oracle reaches the goal on every task and paper difficulty within the horizon") {
  for (const auto& task : task_names()) {
    for (double d : paper_difficulties(task)) {
      MazeEnv env(maze_options(task, d), "test");
      Oracle oracle;
      int worst = 0;
      for (uint64_t seed = 0; seed < 3; ++seed) {
        env.reset({seed});
        StepResult r;
        while (!r.done) r = env.step(oracle.act(env));
        INFO(task << " d=" << d << " seed " << seed << " steps " << r.info.episode_step << "\n" << env.world().grid.str());
        CHECK(r.success);
        CHECK(r.reward == Approx(env.world().goal_reward));
        worst = std::max<int>(worst, static_cast<int>(r.info.episode_step));
      }
      WARN(task << " difficulty " << d << ": oracle needs at most " << worst << " of " << env.spec().horizon << " steps");
    }
  }
}

TEST_CASE("the same seed gives the same episode, another seed another layout") {
  for (const auto& task : task_names()) {
    MazeEnv a(maze_options(task, -1, ObservationMode::kRgbSymbolic), "test"), b(maze_options(task, -1, ObservationMode::kRgbSymbolic), "test");
    a.reset({42});
    b.reset({42});
    REQUIRE(a.observation() == b.observation());
    cec::core::Rng rng(5);
    for (int t = 0; t < 60 && !a.done(); ++t) {
      const int64_t act = rng.uniform_int(0, a.spec().action.num_actions - 1);
      const StepResult ra = a.step(act), rb = b.step(act);
      REQUIRE(*ra.obs == *rb.obs);
      REQUIRE(ra.reward == rb.reward);
      REQUIRE(ra.done == rb.done);
    }
    b.reset({43});
    const World &wa = a.world(), &wb = b.world();
    CHECK((wa.grid.entities != wb.grid.entities || wa.platform_x != wb.platform_x || wa.spawn.x != wb.spawn.x));
  }
}

TEST_CASE("episodes end at the horizon with a timeout and no success") {
  MazeEnvOptions o = maze_options("goal_maze", 20);
  o.horizon = 25;
  MazeEnv env(o, "test");
  env.reset({1});
  StepResult r;
  int steps = 0;
  while (!r.done) r = env.step(3), ++steps;  // look left forever
  CHECK(steps == 25);
  CHECK(r.info.timeout);
  CHECK_FALSE(r.success);
  CHECK_THROWS_AS(env.step(0), cec::Error);
}

TEST_CASE("bad input: unknown task, difficulty out of range, action out of range") {
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const cec::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  const std::string t = message([] { MazeEnv(maze_options("goal_mazes", 5), "cfg.yaml"); });
  CHECK_THAT(t, Catch::Contains("cfg.yaml") && Catch::Contains("goal_maze") && Catch::Contains("irreversible_path") &&
                    Catch::Contains("goal_mazes"));
  CHECK_THAT(message([] { MazeEnv(maze_options("goal_maze", 21), "cfg"); }), Catch::Contains("difficulty") && Catch::Contains("[1, 20]"));
  CHECK_THAT(message([] { MazeEnv(maze_options("goal_maze", 2.5), "cfg"); }), Catch::Contains("integer"));
  CHECK_THAT(message([] { MazeEnv(maze_options("watermaze", 700), "cfg"); }), Catch::Contains("spawn radius"));
  CHECK_THAT(message([] { MazeEnv(maze_options("irreversible_path", 1.5), "cfg"); }), Catch::Contains("[0, 1]"));
  // An observation mode by another name is refused where the config is read, listing the names.
  MazeEnvOptions read;
  CHECK_THROWS_WITH(cec::config::from_yaml(YAML::Load("observation: depth\n"), read, "env", "cfg.yaml"),
                    Catch::Contains("cfg.yaml") && Catch::Contains("'env.observation'") &&
                        Catch::Contains("one of: rgb, symbolic, rgb+symbolic") && Catch::Contains("depth"));
  cec::config::from_yaml(YAML::Load("observation: rgb+symbolic\n"), read, "env", "cfg.yaml");
  CHECK(read.observation == ObservationMode::kRgbSymbolic);
  CHECK(cec::config::to_yaml(read)["observation"].as<std::string>() == "rgb+symbolic");
  MazeEnv env(maze_options("goal_maze", 5), "cfg");
  env.reset({0});
  const std::string a = message([&] { env.step(7); });
  CHECK_THAT(a, Catch::Contains("action") && Catch::Contains("[0, 7)") && Catch::Contains("6=forward_look_right") &&
                    Catch::Contains("found 7"));
  CHECK_THAT(message([&] { env.step(-1); }), Catch::Contains("0=forward"));
  CHECK_THAT(message([&] { env.reset({0, 0.0}); }), Catch::Contains("difficulty"));
}

TEST_CASE("wrappers: reward shaping and action repeat") {
  CHECK(shape_reward(10.0) == Approx(4.8201379));
  CHECK(shape_reward(100.0) == Approx(5.0).epsilon(1e-6));
  CHECK(shape_reward(-1.0) == Approx(-0.3 * 0.9868766));
  CHECK(shape_reward(0.0) == 0.0);

  // Action repeat 2 moves as far in one step as two plain steps, and keeps the agent-step horizon.
  MazeEnvOptions o = maze_options("watermaze", 150);
  MazeEnv plain(o, "test");
  o.action_repeat = 2;
  o.reward_shaping = true;
  auto wrapped = make_env(o, "test");
  CHECK(wrapped->spec().horizon == plain.spec().horizon);
  MazeEnv* inner = find_maze_env(*wrapped);
  REQUIRE(inner != nullptr);
  plain.reset({9});
  wrapped->reset({9});
  plain.step(0);
  plain.step(0);
  const StepResult r = wrapped->step(0);
  CHECK(inner->pose().x == Approx(plain.pose().x));
  CHECK(inner->pose().y == Approx(plain.pose().y));
  CHECK(r.info.episode_step == 1);
  CHECK(inner->episode_step() == 2);

  // Shaped success reward of the oracle on the wrapped env.
  Oracle oracle;
  StepResult s;
  while (!s.done) s = wrapped->step(oracle.act(*inner));
  CHECK(s.success);
  CHECK(s.reward == Approx(shape_reward(10.0)));
  CHECK(s.info.raw_reward == Approx(10.0));
}
