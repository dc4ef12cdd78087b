// Task definitions and per-episode world generation.
#include "envs/maze/tasks.h"

#include <cmath>
#include <deque>
#include <sstream>

#include "cec/core/error.h"
#include "cec/core/rng.h"
#include "envs/maze/irreversible_path.h"
#include "envs/maze/maze_generator.h"

namespace cec::envs::maze {

namespace {

constexpr double kDeg = M_PI / 180.0;

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::array<Rgb, 64> shuffled_palette(core::Rng& rng) {
  const auto base = base_palette();
  std::vector<Rgb> v(base.begin(), base.end());
  core::shuffle(v, rng);
  std::array<Rgb, 64> out;
  std::copy(v.begin(), v.end(), out.begin());
  return out;
}

std::vector<std::array<int, 2>> cells_with(const TextGrid& g, char entity) {
  std::vector<std::array<int, 2>> out;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if (g.at(x, y) == entity) out.push_back({x, y});
  return out;
}

// Shortest open path between two cells (4-neighbour BFS), as a list of cells.
std::vector<std::array<int, 2>> bfs_path(const TextGrid& g, std::array<int, 2> from, std::array<int, 2> to) {
  std::vector<int> prev(static_cast<size_t>(g.width) * g.height, -1);
  std::deque<int> q{from[1] * g.width + from[0]};
  prev[q.front()] = q.front();
  const int target = to[1] * g.width + to[0];
  while (!q.empty() && prev[target] < 0) {
    const int c = q.front();
    q.pop_front();
    for (auto [dx, dy] : {std::array<int, 2>{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int nx = c % g.width + dx, ny = c / g.width + dy;
      if (g.open(nx, ny) && prev[ny * g.width + nx] < 0) {
        prev[ny * g.width + nx] = c;
        q.push_back(ny * g.width + nx);
      }
    }
  }
  std::vector<std::array<int, 2>> path;
  if (prev[target] < 0) return path;
  for (int c = target;; c = prev[c]) {
    path.push_back({c % g.width, c / g.width});
    if (prev[c] == c) break;
  }
  return path;
}

World goal_maze_world(const TaskDef& task, int rooms, core::Rng& rng) {
  const bool obstructed = task.kind == TaskKind::kObstructedGoalMaze;
  MazeGenOptions mo;
  mo.rooms = rooms;
  mo.extra_connection_probability = obstructed ? 0.35 : 0.0;
  GeneratedMaze m = generate_maze(mo, rng);
  World w;
  w.kind = WorldKind::kGrid;
  w.goal_reward = task.goal_reward;
  w.palette = shuffled_palette(rng);
  const auto goals = cells_with(m.grid, kGoal);
  const auto g = goals[rng.uniform_int(0, static_cast<int64_t>(goals.size()) - 1)];
  // Spawn in another room than the goal's when there is one.
  std::vector<std::array<int, 2>> spawns;
  for (const auto& s : cells_with(m.grid, kSpawn))
    if (rooms == 1 || m.grid.var(s[0], s[1]) != m.grid.var(g[0], g[1])) spawns.push_back(s);
  const auto s = spawns[rng.uniform_int(0, static_cast<int64_t>(spawns.size()) - 1)];
  if (obstructed) {
    // Keep the doors of one shortest spawn-goal path open; close each other door with p = 0.5.
    std::vector<char> keep(m.grid.entities.size(), 0);
    for (const auto& c : bfs_path(m.grid, s, g)) keep[c[1] * m.grid.width + c[0]] = 1;
    for (int y = 0; y < m.grid.height; ++y)
      for (int x = 0; x < m.grid.width; ++x)
        if (m.grid.at(x, y) == kDoor && !keep[y * m.grid.width + x] && rng.bernoulli(0.5)) m.grid.at(x, y) = kClosedDoor;
  }
  w.grid = std::move(m.grid);
  w.goal_x = g[0], w.goal_y = g[1];
  w.spawn = {s[0] + 0.5, s[1] + 0.5, rng.uniform() * 2 * M_PI - M_PI, 0};
  return w;
}

World watermaze_world(const TaskDef& task, double spawn_radius_units, core::Rng& rng) {
  World w;
  w.kind = WorldKind::kArena;
  w.goal_reward = task.goal_reward;
  w.palette = base_palette();  // the distal cues are the same in every episode
  w.wall_height = 1.5;
  w.arena_radius = 7.68;
  const int side = 18;
  w.arena_cx = w.arena_cy = side / 2.0;
  // The raster is for the symbolic view and the map: open cells have their centre inside.
  w.grid = TextGrid(side, side);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const double ox = x + 0.5 - w.arena_cx, oy = y + 0.5 - w.arena_cy;
      if (std::hypot(ox, oy) < w.arena_radius) {
        w.grid.at(x, y) = kFloor;
      } else {
        const double ang = std::atan2(oy, ox) + M_PI;
        w.grid.var(x, y) = region_letter(std::min(7, static_cast<int>(ang / (M_PI / 4))));
      }
    }
  w.platform_half = 0.64;
  const double r = spawn_radius_units / 100.0 * std::sqrt(rng.uniform()), a = rng.uniform() * 2 * M_PI;
  w.platform_x = w.arena_cx + r * std::cos(a);
  w.platform_y = w.arena_cy + r * std::sin(a);
  for (;;) {  // near the wall, facing the centre, never on the platform
    const double sa = rng.uniform() * 2 * M_PI;
    w.spawn = {w.arena_cx + 7.0 * std::cos(sa), w.arena_cy + 7.0 * std::sin(sa), std::remainder(sa + M_PI, 2 * M_PI), 0};
    if (!at_goal(w, w.spawn)) break;
  }
  return w;
}

World irreversible_world(const TaskDef& task, double d, core::Rng& rng) {
  IrreversiblePath ip = generate_irreversible_path(d, rng);
  World w;
  w.kind = WorldKind::kSky;
  w.goal_reward = task.goal_reward;
  w.palette = shuffled_palette(rng);
  w.height.assign(ip.grid.entities.size(), 0);
  for (int y = 0; y < ip.grid.height; ++y)
    for (int x = 0; x < ip.grid.width; ++x)
      if (ip.grid.open(x, y)) w.height[y * ip.grid.width + x] = digit_height(ip.grid.var(x, y));
  w.grid = std::move(ip.grid);
  w.goal_x = ip.goal_x, w.goal_y = ip.goal_y;
  w.spawn = {ip.start_x + 0.5, ip.start_y + 0.5, rng.uniform() * 2 * M_PI - M_PI, 0};
  return w;
}

}  // namespace

std::array<Rgb, 64> base_palette() {
  std::array<Rgb, 64> p;
  for (int i = 0; i < 64; ++i) {
    double h = std::fmod(i * 0.61803398875, 1.0);
    if (h > 0.10 && h < 0.19) h += 0.1;  // keep clear of the goal's gold
    const double s = (i % 3 == 0) ? 0.85 : (i % 3 == 1 ? 0.6 : 0.4);
    const double v = (i % 2 == 0) ? 0.9 : 0.6;
    const double c = v * s, hp = h * 6, x = c * (1 - std::abs(std::fmod(hp, 2.0) - 1)), m = v - c;
    double r = 0, g = 0, b = 0;
    if (hp < 1) r = c, g = x;
    else if (hp < 2) r = x, g = c;
    else if (hp < 3) g = c, b = x;
    else if (hp < 4) g = x, b = c;
    else if (hp < 5) r = x, b = c;
    else r = c, b = x;
    p[i] = {static_cast<uint8_t>((r + m) * 255), static_cast<uint8_t>((g + m) * 255), static_cast<uint8_t>((b + m) * 255)};
  }
  return p;
}

const std::vector<TaskDef>& task_defs() {
  static const std::vector<TaskDef> defs{
      {TaskKind::kGoalMaze, "goal_maze", "room count", 1, 20, true, 20, {5, 10, 15, 20}, 900, 10.0},
      {TaskKind::kObstructedGoalMaze, "obstructed_goal_maze", "room count", 1, 20, true, 20, {5, 10, 15, 20}, 900, 10.0},
      {TaskKind::kWatermaze, "watermaze", "spawn radius (units)", 0, 600, false, 580, {150, 300, 450, 580}, 300, 10.0},
      {TaskKind::kIrreversiblePath, "irreversible_path", "built-in difficulty", 0, 1, false, 0.9,
       {0.1, 0.3, 0.5, 0.7, 0.9, 1.0}, 600, 100.0},
  };
  return defs;
}

const TaskDef& find_task(const std::string& name, const std::string& where) {
  std::string valid;
  for (const auto& t : task_defs()) {
    if (t.name == name) return t;
    valid += (valid.empty() ? "" : ", ") + t.name;
  }
  fail_input(where, "task", "one of: " + valid, "'" + name + "'");
}

void check_difficulty(const TaskDef& t, double d, const std::string& where) {
  const bool ok = std::isfinite(d) && d >= t.min_difficulty && d <= t.max_difficulty &&
                  (!t.integer_difficulty || d == std::floor(d));
  if (!ok)
    fail_input(where, "difficulty",
               "the " + t.knob + " of " + t.name + ": " + (t.integer_difficulty ? "an integer" : "a number") +
                   " in [" + fmt(t.min_difficulty) + ", " + fmt(t.max_difficulty) + "]",
               fmt(d));
}

const ActionSet& action_set(TaskKind kind) {
  const double s = kLookSmallDeg * kDeg, l = kLookLargeDeg * kDeg, v = kLookVerticalDeg * kDeg;
  static const ActionSet seven{
      {"forward", "strafe_left", "strafe_right", "look_left", "look_right", "forward_look_left", "forward_look_right"},
      {{kMoveSpeed, 0, 0, 0}, {0, -kStrafeSpeed, 0, 0}, {0, kStrafeSpeed, 0, 0}, {0, 0, -s, 0}, {0, 0, s, 0},
       {kMoveSpeed, 0, -s, 0}, {kMoveSpeed, 0, s, 0}}};
  static const ActionSet fifteen{
      {"forward", "backward", "strafe_left", "strafe_right", "look_left", "look_right", "look_left_large",
       "look_right_large", "look_up", "look_down", "forward_look_left", "forward_look_right",
       "forward_look_left_large", "forward_look_right_large", "fire"},
      {{kMoveSpeed, 0, 0, 0}, {-kMoveSpeed, 0, 0, 0}, {0, -kStrafeSpeed, 0, 0}, {0, kStrafeSpeed, 0, 0},
       {0, 0, -s, 0}, {0, 0, s, 0}, {0, 0, -l, 0}, {0, 0, l, 0}, {0, 0, 0, v}, {0, 0, 0, -v},
       {kMoveSpeed, 0, -s, 0}, {kMoveSpeed, 0, s, 0}, {kMoveSpeed, 0, -l, 0}, {kMoveSpeed, 0, l, 0}, {0, 0, 0, 0}}};
  return kind == TaskKind::kWatermaze ? fifteen : seven;
}

World make_world(const TaskDef& task, double difficulty, uint64_t seed) {
  core::Rng rng(core::mix_seed(seed, static_cast<uint64_t>(task.kind)));
  switch (task.kind) {
    case TaskKind::kGoalMaze:
    case TaskKind::kObstructedGoalMaze: return goal_maze_world(task, static_cast<int>(difficulty), rng);
    case TaskKind::kWatermaze: return watermaze_world(task, difficulty, rng);
    case TaskKind::kIrreversiblePath: return irreversible_world(task, difficulty, rng);
  }
  throw Error("make_world: unknown task kind");
}

}  // namespace cec::envs::maze
