// The four maze tasks (envs/maze/tasks.h) directly: the table of knobs, ranges and horizons
// (docs/maze.md), the difficulty checks at their edges, the action sets' motions in the frame
// world.h documents, the per-episode worlds each task draws from a seed, and the palette. The
// same errors reached through MazeEnv are in test_maze_env.cpp.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <set>

#include "cec/core/error.h"
#include "envs/maze/renderer.h"
#include "envs/maze/tasks.h"

using namespace cec::envs::maze;

namespace {

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const cec::InputError& e) {
    return e.what();
  }
  return "no InputError";
}

constexpr double kDeg = M_PI / 180;

bool same_motion(const Motion& a, const Motion& b) {
  return a.forward == Approx(b.forward) && a.strafe == Approx(b.strafe) && a.turn == Approx(b.turn) &&
         a.look == Approx(b.look);
}

}  // namespace

TEST_CASE("tasks: the table of docs/maze.md (knob range, test level, horizon, goal reward)", "[tasks]") {
  const auto& d = task_defs();
  REQUIRE(d.size() == 4);
  struct Row {
    const char* name;
    TaskKind kind;
    double lo, hi, test;
    bool integer;
    int horizon;
    double reward;
  };
  const Row rows[] = {{"goal_maze", TaskKind::kGoalMaze, 1, 20, 20, true, 900, 10},
                      {"obstructed_goal_maze", TaskKind::kObstructedGoalMaze, 1, 20, 20, true, 900, 10},
                      {"watermaze", TaskKind::kWatermaze, 0, 600, 580, false, 300, 10},
                      {"irreversible_path", TaskKind::kIrreversiblePath, 0, 1, 0.9, false, 600, 100}};
  for (size_t i = 0; i < 4; ++i) {
    INFO(rows[i].name);
    CHECK(d[i].name == rows[i].name);
    CHECK(d[i].kind == rows[i].kind);
    CHECK(d[i].min_difficulty == rows[i].lo);
    CHECK(d[i].max_difficulty == rows[i].hi);
    CHECK(d[i].test_difficulty == rows[i].test);
    CHECK(d[i].integer_difficulty == rows[i].integer);
    CHECK(d[i].horizon == rows[i].horizon);
    CHECK(d[i].goal_reward == rows[i].reward);
    CHECK(&find_task(rows[i].name, "t") == &d[i]);
    // The paper's levels are inside the range and end with the test level (then 1.0 OOD).
    for (double level : d[i].paper_levels) CHECK_NOTHROW(check_difficulty(d[i], level, "t"));
    const bool ood = rows[i].kind == TaskKind::kIrreversiblePath;
    CHECK(d[i].paper_levels[d[i].paper_levels.size() - (ood ? 2 : 1)] == rows[i].test);
  }
  const std::string e = input_error([] { find_task("maze", "run.yaml"); });
  CHECK_THAT(e, Catch::StartsWith("run.yaml: task: expected one of: goal_maze, obstructed_goal_maze, watermaze, "
                                  "irreversible_path, found 'maze'"));
}

TEST_CASE("tasks: difficulty checks are inclusive at both ends, integers where the knob counts", "[tasks]") {
  const TaskDef& rooms = find_task("goal_maze", "t");
  const TaskDef& radius = find_task("watermaze", "t");
  const TaskDef& ip = find_task("irreversible_path", "t");
  CHECK_NOTHROW(check_difficulty(rooms, 1, "t"));
  CHECK_NOTHROW(check_difficulty(rooms, 20, "t"));
  CHECK_THROWS_AS(check_difficulty(rooms, 0, "t"), cec::InputError);
  CHECK_THROWS_AS(check_difficulty(rooms, 21, "t"), cec::InputError);
  CHECK_THROWS_AS(check_difficulty(rooms, 4.5, "t"), cec::InputError);
  CHECK_NOTHROW(check_difficulty(radius, 0, "t"));
  CHECK_NOTHROW(check_difficulty(radius, 600, "t"));
  CHECK_NOTHROW(check_difficulty(radius, 123.25, "t"));
  CHECK_THROWS_AS(check_difficulty(radius, 600.5, "t"), cec::InputError);
  CHECK_THROWS_AS(check_difficulty(radius, -0.1, "t"), cec::InputError);
  CHECK_NOTHROW(check_difficulty(ip, 0, "t"));
  CHECK_NOTHROW(check_difficulty(ip, 1, "t"));
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()})
    CHECK_THROWS_AS(check_difficulty(ip, bad, "t"), cec::InputError);
  CHECK(input_error([&] { check_difficulty(rooms, 21, "cfg"); }) ==
        "cfg: difficulty: expected the room count of goal_maze: an integer in [1, 20], found 21");
  CHECK(input_error([&] { check_difficulty(radius, 601, "cfg"); }) ==
        "cfg: difficulty: expected the spawn radius (units) of watermaze: a number in [0, 600], found 601");
}

TEST_CASE("tasks: action sets move as their names say (0.3 / 0.2 cells, 15/45/10 degrees)", "[tasks]") {
  const ActionSet& seven = action_set(TaskKind::kGoalMaze);
  CHECK(&action_set(TaskKind::kObstructedGoalMaze) == &seven);
  CHECK(&action_set(TaskKind::kIrreversiblePath) == &seven);
  const ActionSet& fifteen = action_set(TaskKind::kWatermaze);
  REQUIRE(seven.names.size() == 7);
  REQUIRE(seven.motions.size() == 7);
  REQUIRE(fifteen.names.size() == 15);
  REQUIRE(fifteen.motions.size() == 15);
  // Hand-written expectation per name: turning right and looking up are positive (world.h).
  auto expected = [](const std::string& n) {
    Motion m;
    if (n.rfind("forward", 0) == 0) m.forward = 0.3;
    if (n == "backward") m.forward = -0.3;
    if (n == "strafe_left") m.strafe = -0.2;
    if (n == "strafe_right") m.strafe = 0.2;
    const double turn = n.find("_large") != std::string::npos ? 45 * kDeg : 15 * kDeg;
    if (n.find("look_left") != std::string::npos) m.turn = -turn;
    if (n.find("look_right") != std::string::npos) m.turn = turn;
    if (n == "look_up") m.look = 10 * kDeg;
    if (n == "look_down") m.look = -10 * kDeg;
    return m;
  };
  for (const ActionSet* set : {&seven, &fifteen}) {
    CHECK(std::set<std::string>(set->names.begin(), set->names.end()).size() == set->names.size());
    for (size_t i = 0; i < set->names.size(); ++i) {
      INFO(set->names[i]);
      CHECK(same_motion(set->motions[i], expected(set->names[i])));
    }
  }
  CHECK(seven.names[0] == "forward");
  CHECK(fifteen.names.back() == "fire");  // a no-op in our watermaze
}

TEST_CASE("tasks: worlds are a function of (task, difficulty, seed)", "[tasks]") {
  for (const auto& def : task_defs()) {
    const World a = make_world(def, def.test_difficulty, 5), b = make_world(def, def.test_difficulty, 5);
    INFO(def.name);
    CHECK(a.grid.entities == b.grid.entities);
    CHECK(a.grid.variations == b.grid.variations);
    CHECK(a.spawn.x == b.spawn.x);
    CHECK(a.spawn.y == b.spawn.y);
    CHECK(a.spawn.heading == b.spawn.heading);
    CHECK(a.goal_x == b.goal_x);
    CHECK(a.platform_x == b.platform_x);
    CHECK(a.palette == b.palette);
    CHECK(a.goal_reward == def.goal_reward);
    // Over a few seeds the episodes differ (layout, spawn or platform).
    std::set<std::tuple<std::string, double, double, double>> seen;
    for (uint64_t s = 0; s < 6; ++s) {
      const World w = make_world(def, def.test_difficulty, s);
      seen.insert({w.grid.entities, w.spawn.x, w.spawn.heading, w.platform_x});
      CHECK(w.spawn.heading >= -M_PI);
      CHECK(w.spawn.heading < M_PI);
    }
    CHECK(seen.size() == 6);
  }
}

TEST_CASE("tasks: grid worlds put the goal on a 'G' cell and the spawn on a 'P' cell's centre", "[tasks]") {
  for (const char* name : {"goal_maze", "obstructed_goal_maze"})
    for (int rooms : {1, 3, 12}) {
      const TaskDef& def = find_task(name, "t");
      for (uint64_t s = 0; s < 4; ++s) {
        const World w = make_world(def, rooms, s);
        INFO(name << " rooms " << rooms << " seed " << s << "\n" << w.grid.str());
        CHECK(w.kind == WorldKind::kGrid);
        CHECK(w.height.empty());
        CHECK(w.grid.count('G') == rooms);  // every room keeps its candidate; one is the goal
        CHECK(w.grid.at(w.goal_x, w.goal_y) == 'G');
        const int sx = static_cast<int>(std::floor(w.spawn.x)), sy = static_cast<int>(std::floor(w.spawn.y));
        CHECK(w.grid.at(sx, sy) == 'P');
        CHECK(w.spawn.x - sx == 0.5);
        CHECK(w.spawn.y - sy == 0.5);
        if (def.kind == TaskKind::kGoalMaze) CHECK(w.grid.count('X') == 0);
      }
    }
  const TaskDef& ipd = find_task("irreversible_path", "t");
  for (uint64_t s = 0; s < 4; ++s) {
    const World w = make_world(ipd, 0.7, s);
    INFO(w.grid.str());
    CHECK(w.kind == WorldKind::kSky);
    REQUIRE(w.height.size() == w.grid.entities.size());
    // Heights are the variation digits of the platforms; the start is the highest one.
    int highest = 0;
    for (int y = 0; y < w.grid.height; ++y)
      for (int x = 0; x < w.grid.width; ++x) {
        const char v = w.grid.var(x, y);
        const int digit = v >= '0' && v <= '9' ? v - '0' : v >= 'A' && v <= 'Z' ? 10 + v - 'A' : v >= 'a' ? 36 + v - 'a' : 0;
        CHECK(w.cell_height(x, y) == (w.grid.open(x, y) ? digit : 0));
        highest = std::max(highest, w.cell_height(x, y));
      }
    CHECK(w.cell_height(static_cast<int>(w.spawn.x), static_cast<int>(w.spawn.y)) == highest);
    CHECK(w.grid.at(w.goal_x, w.goal_y) == 'G');
    CHECK(w.cell_height(w.goal_x, w.goal_y) < highest);
  }
}

TEST_CASE("tasks: the watermaze arena, its platform within the spawn radius, its raster", "[tasks]") {
  const TaskDef& def = find_task("watermaze", "t");
  for (double radius : {0.0, 150.0, 600.0}) {
    for (uint64_t s = 0; s < 5; ++s) {
      const World w = make_world(def, radius, s);
      CHECK(w.kind == WorldKind::kArena);
      CHECK(w.arena_cx == 9.0);
      CHECK(w.arena_cy == 9.0);
      CHECK(w.arena_radius == 7.68);  // 768 units
      CHECK(w.platform_half == 0.64);  // a 128-unit square
      CHECK(std::hypot(w.platform_x - 9, w.platform_y - 9) <= radius / 100 + 1e-12);
      CHECK(std::hypot(w.spawn.x - 9, w.spawn.y - 9) == Approx(7.0));
      CHECK_FALSE(at_goal(w, w.spawn));
      // The raster: a cell is floor exactly when its centre lies inside the wall.
      REQUIRE(w.grid.width == 18);
      for (int y = 0; y < 18; ++y)
        for (int x = 0; x < 18; ++x) CHECK(w.grid.open(x, y) == (std::hypot(x + 0.5 - 9, y + 0.5 - 9) < 7.68));
    }
  }
  // The distal cues (palette) are the same in every watermaze episode.
  CHECK(make_world(def, 300, 1).palette == make_world(def, 300, 2).palette);
  CHECK(make_world(def, 300, 1).palette == base_palette());
}

TEST_CASE("tasks: 64 distinct region colours, none near the goal's gold", "[tasks]") {
  const auto p = base_palette();
  std::set<std::tuple<int, int, int>> distinct;
  for (const Rgb& c : p) {
    distinct.insert({c.r, c.g, c.b});
    const double r = c.r / 255.0, g = c.g / 255.0, b = c.b / 255.0;
    const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), chroma = mx - mn;
    REQUIRE(chroma > 0);
    double hue = mx == r ? std::fmod((g - b) / chroma, 6.0) : mx == g ? (b - r) / chroma + 2 : (r - g) / chroma + 4;
    hue = std::fmod(hue / 6 + 1, 1.0);
    INFO("colour " << int(c.r) << "," << int(c.g) << "," << int(c.b) << " hue " << hue);
    CHECK((hue < 0.10 || hue >= 0.19));  // gold (255, 215, 0) has hue 0.14
    const double dr = c.r - kGoalColour.r, dg = c.g - kGoalColour.g, db = c.b - kGoalColour.b;
    CHECK(std::sqrt(dr * dr + dg * dg + db * db) > 60);
  }
  CHECK(distinct.size() == 64);
}
