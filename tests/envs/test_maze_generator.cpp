// Maze layouts: connectivity, room count, no dead ends or U-bends, text-grid round trip, and the
// irreversible path's formulas and tree of step-down platforms.
#include <catch2/catch.hpp>

#include <array>
#include <deque>
#include <set>

#include "envs/maze/irreversible_path.h"
#include "envs/grid_bfs.h"
#include "envs/maze/maze_generator.h"

using namespace cec::envs::maze;

namespace {

// Independent BFS over open cells (not walls '*' nor closed doors 'X'): steps from (x0, y0).
std::vector<int> bfs(const TextGrid& g, int x0, int y0) {
  return test::grid_bfs(g, x0, y0, [&](int, int, int nx, int ny) {
    const char e = g.at(nx, ny);
    return e != '*' && e != 'X';
  });
}

bool in_room(const GeneratedMaze& m, int x, int y) {
  for (const auto& r : m.rooms)
    if (r.contains(x, y)) return true;
  return false;
}

}  // namespace

TEST_CASE("maze generator: connected, requested room count, every spawn reaches every goal") {
  for (int rooms : {1, 5, 10, 15, 20}) {
    for (uint64_t seed = 0; seed < 5; ++seed) {
      cec::core::Rng rng(seed);
      MazeGenOptions o;
      o.rooms = rooms;
      const GeneratedMaze m = generate_maze(o, rng);
      const TextGrid& g = m.grid;
      INFO("rooms " << rooms << " seed " << seed << "\n" << g.str());
      REQUIRE(static_cast<int>(m.rooms.size()) == rooms);
      REQUIRE(g.count('G') == rooms);
      REQUIRE(g.count('P') == rooms);
      // Rooms are 3x3, inside the border and pairwise separated by walls.
      std::set<char> letters;
      for (size_t i = 0; i < m.rooms.size(); ++i) {
        const Room& a = m.rooms[i];
        CHECK(a.w == 3);
        CHECK(a.h == 3);
        CHECK(a.x >= 1);
        CHECK(a.x + a.w <= g.width - 1);
        letters.insert(a.region);
        for (size_t j = i + 1; j < m.rooms.size(); ++j) {
          const Room& b = m.rooms[j];
          CHECK((a.x + a.w < b.x || b.x + b.w < a.x || a.y + a.h < b.y || b.y + b.h < a.y));
        }
        for (int y = a.y; y < a.y + a.h; ++y)
          for (int x = a.x; x < a.x + a.w; ++x) CHECK(g.var(x, y) == a.region);
      }
      CHECK(static_cast<int>(letters.size()) == rooms);
      // The border is wall; every open cell is reachable from the first goal candidate.
      for (int i = 0; i < g.width; ++i) {
        CHECK(g.at(i, 0) == '*');
        CHECK(g.at(i, g.height - 1) == '*');
        CHECK(g.at(0, i) == '*');
        CHECK(g.at(g.width - 1, i) == '*');
      }
      const size_t first_goal = g.entities.find('G');
      const auto d = bfs(g, static_cast<int>(first_goal % g.width), static_cast<int>(first_goal / g.width));
      for (size_t c = 0; c < g.entities.size(); ++c)
        if (g.entities[c] != '*') CHECK(d[c] >= 0);
      // Dead ends removed: outside rooms, every open cell continues both ways.
      for (int y = 1; y < g.height - 1; ++y)
        for (int x = 1; x < g.width - 1; ++x) {
          if (g.at(x, y) == '*' || in_room(m, x, y)) continue;
          const int deg = (g.at(x + 1, y) != '*') + (g.at(x - 1, y) != '*') + (g.at(x, y + 1) != '*') + (g.at(x, y - 1) != '*');
          CHECK(deg >= 2);
        }
      // Doors are exactly the open cells outside rooms that touch a room.
      for (int y = 1; y < g.height - 1; ++y)
        for (int x = 1; x < g.width - 1; ++x) {
          if (g.at(x, y) == '*' || in_room(m, x, y)) continue;
          const bool touches = in_room(m, x + 1, y) || in_room(m, x - 1, y) || in_room(m, x, y + 1) || in_room(m, x, y - 1);
          CHECK((g.at(x, y) == 'D') == touches);
        }
    }
  }
}

TEST_CASE("maze generator: no U-bends (a 3-segment detour around a single wall cell)") {
  for (uint64_t seed = 0; seed < 10; ++seed) {
    cec::core::Rng rng(100 + seed);
    MazeGenOptions o;
    o.rooms = 10;
    const GeneratedMaze m = generate_maze(o, rng);
    const TextGrid& g = m.grid;
    INFO(g.str());
    // A U-bend: a wall cell J between two open cells A and D in a line, joined by a corridor of
    // exactly 6 steps through corridor cells. Without U-bends that detour never exists.
    for (int y = 1; y < g.height - 1; ++y)
      for (int x = 1; x < g.width - 1; ++x) {
        if (g.at(x, y) != '*') continue;
        for (auto [dx, dy] : {std::array<int, 2>{1, 0}, {0, 1}}) {
          const int ax = x - dx, ay = y - dy, bx = x + dx, by = y + dy;
          if (g.at(ax, ay) == '*' || g.at(bx, by) == '*' || in_room(m, ax, ay) || in_room(m, bx, by)) continue;
          // Only plain corridor cells count: a detour through a room, or through a junction where
          // another corridor or a door joins, is not a U-bend.
          TextGrid corridors = g;
          for (int cy = 1; cy < g.height - 1; ++cy)
            for (int cx = 1; cx < g.width - 1; ++cx) {
              const int deg = (g.at(cx + 1, cy) != '*') + (g.at(cx - 1, cy) != '*') + (g.at(cx, cy + 1) != '*') +
                              (g.at(cx, cy - 1) != '*');
              const bool end = (cx == ax && cy == ay) || (cx == bx && cy == by);
              if (in_room(m, cx, cy) || g.at(cx, cy) == 'D' || (deg > 2 && !end)) corridors.at(cx, cy) = '*';
            }
          if (corridors.at(ax, ay) == '*' || corridors.at(bx, by) == '*') continue;
          const auto d = bfs(corridors, ax, ay);
          INFO("wall cell " << x << "," << y);
          CHECK(d[by * g.width + bx] != 6);
        }
      }
  }
}

TEST_CASE("maze generator: the maze grows with the room count") {
  CHECK(maze_side_for_rooms(1) < maze_side_for_rooms(2));  // small ladders are distinct mazes
  CHECK(maze_side_for_rooms(2) < maze_side_for_rooms(3));
  CHECK(maze_side_for_rooms(3) < maze_side_for_rooms(4));
  CHECK(maze_side_for_rooms(4) < maze_side_for_rooms(5));
  CHECK(maze_side_for_rooms(5) < maze_side_for_rooms(10));
  CHECK(maze_side_for_rooms(10) < maze_side_for_rooms(20));
  CHECK(maze_side_for_rooms(20) % 2 == 1);
}

TEST_CASE("text grid: printing and parsing round-trip") {
  const std::string e = "*****\n*P G*\n**D**\n*   *\n*****\n";
  const std::string v = ".....\n.AAA.\n..A..\n.bbb.\n.....\n";
  const TextGrid g = TextGrid::parse(e, v);
  CHECK(g.width == 5);
  CHECK(g.height == 5);
  CHECK(g.at(1, 1) == 'P');
  CHECK(g.var(2, 3) == 'b');
  CHECK(g.open(2, 2));
  CHECK_FALSE(g.open(0, 0));
  CHECK(g.str() == e + "\n" + v);
}

TEST_CASE("irreversible path: DeepMind Lab's size, path and extra-step formulas") {
  struct Row {
    double d;
    int size, paths, extra;
  };
  // Worked by hand from size = 4 + floor(6d + .5), paths = 1 + floor(7d + .5), extra = floor(size (.3 + d)).
  for (const Row& r : {Row{0.1, 5, 2, 2}, Row{0.3, 6, 3, 3}, Row{0.5, 7, 5, 5}, Row{0.7, 8, 6, 8}, Row{0.9, 9, 7, 10},
                       Row{1.0, 10, 8, 13}}) {
    const auto p = IrreversiblePathParams::from_difficulty(r.d);
    INFO("d = " << r.d);
    CHECK(p.size == r.size);
    CHECK(p.paths == r.paths);
    CHECK(p.max_extra_steps == r.extra);
  }
}

TEST_CASE("irreversible path: platforms only step down, start and goal thirds, goal reachable") {
  for (double d : {0.1, 0.3, 0.5, 0.7, 0.9, 1.0}) {
    for (uint64_t seed = 0; seed < 8; ++seed) {
      cec::core::Rng rng(seed);
      const IrreversiblePath ip = generate_irreversible_path(d, rng);
      const TextGrid& g = ip.grid;
      const auto p = IrreversiblePathParams::from_difficulty(d);
      INFO("d " << d << " seed " << seed << "\n" << g.str());
      REQUIRE(g.width == p.size);
      const int third = std::max(1, p.size / 3);
      CHECK(ip.start_y < third);
      CHECK(ip.goal_y >= p.size - third);
      CHECK(g.at(ip.start_x, ip.start_y) == 'P');
      CHECK(g.at(ip.goal_x, ip.goal_y) == 'G');
      CHECK(ip.paths_placed >= 1);
      CHECK(ip.paths_placed <= p.paths);
      const int manhattan = std::abs(ip.goal_x - ip.start_x) + std::abs(ip.goal_y - ip.start_y);
      CHECK(ip.goal_path_length >= manhattan);
      CHECK(ip.goal_path_length <= manhattan + p.max_extra_steps);
      // Neighbouring platforms never share a height, so every move is strictly down one way and
      // impossible the other way; the start is the highest platform.
      const int start_h = digit_height(g.var(ip.start_x, ip.start_y));
      for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
          if (!g.open(x, y)) continue;
          CHECK(digit_height(g.var(x, y)) <= start_h);
          if (g.open(x + 1, y)) CHECK(std::abs(digit_height(g.var(x, y)) - digit_height(g.var(x + 1, y))) == 1);
          if (g.open(x, y + 1)) CHECK(std::abs(digit_height(g.var(x, y)) - digit_height(g.var(x, y + 1))) == 1);
        }
      // Directed BFS (only level or down) from the start reaches the goal.
      std::vector<char> seen(g.entities.size(), 0);
      std::deque<int> q{ip.start_y * g.width + ip.start_x};
      seen[q.front()] = 1;
      while (!q.empty()) {
        const int c = q.front();
        q.pop_front();
        const int x = c % g.width, y = c / g.width;
        const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
        for (auto& n : nb) {
          if (!g.open(n[0], n[1]) || seen[n[1] * g.width + n[0]]) continue;
          if (digit_height(g.var(n[0], n[1])) > digit_height(g.var(x, y))) continue;
          seen[n[1] * g.width + n[0]] = 1;
          q.push_back(n[1] * g.width + n[0]);
        }
      }
      CHECK(seen[ip.goal_y * g.width + ip.goal_x]);
    }
  }
}
