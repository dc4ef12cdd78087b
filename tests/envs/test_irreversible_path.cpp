// Irreversible Path layouts (envs/maze/irreversible_path.h) checked as a graph, by searches
// written here: the platforms form one tree rooted at the start, the goal path's length is the
// tree distance and the height drop, every platform lies below the start and none leads back,
// the dead ends are the placed branches; and the base-62 height digits. The difficulty formulas,
// thirds and the one-level steps are in test_maze_generator.cpp.
#include <catch2/catch.hpp>

#include <array>
#include <deque>

#include "cec/core/error.h"
#include "envs/grid_bfs.h"
#include "envs/maze/irreversible_path.h"

using namespace cec::envs::maze;

namespace {

std::array<std::array<int, 2>, 4> neighbours(int x, int y) { return {{{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}}}; }

// BFS distances from (x0, y0) over platforms; `downhill` allows only moves to a lower platform.
std::vector<int> search(const TextGrid& g, int x0, int y0, bool downhill) {
  return test::grid_bfs(g, x0, y0, [&](int x, int y, int nx, int ny) {
    return g.open(nx, ny) && (!downhill || digit_height(g.var(nx, ny)) < digit_height(g.var(x, y)));
  });
}

int degree(const TextGrid& g, int x, int y) {
  int k = 0;
  for (const auto& [nx, ny] : neighbours(x, y)) k += g.open(nx, ny);
  return k;
}

}  // namespace

TEST_CASE("irreversible path: height digits are base 62 and round-trip", "[irreversible_path]") {
  CHECK(height_digit(0) == '0');
  CHECK(height_digit(9) == '9');
  CHECK(height_digit(10) == 'A');
  CHECK(height_digit(35) == 'Z');
  CHECK(height_digit(36) == 'a');
  CHECK(height_digit(61) == 'z');
  for (int h = 0; h < 62; ++h) CHECK(digit_height(height_digit(h)) == h);
  for (char c : {'.', '*', ' ', '-', '~'}) CHECK(digit_height(c) == -1);
  CHECK_THROWS_AS(height_digit(62), cec::Error);
  CHECK_THROWS_AS(height_digit(-1), cec::Error);
}

TEST_CASE("irreversible path: the platforms are one tree, its start-goal path is the goal path",
          "[irreversible_path]") {
  for (double d : {0.0, 0.1, 0.5, 0.9, 1.0}) {
    for (uint64_t seed = 0; seed < 10; ++seed) {
      cec::core::Rng rng(1000 + seed);
      const IrreversiblePath ip = generate_irreversible_path(d, rng);
      const TextGrid& g = ip.grid;
      INFO("d " << d << " seed " << seed << "\n" << g.str());
      int platforms = 0, edges = 0, lowest = 99;
      for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
          if (!g.open(x, y)) continue;
          ++platforms;
          edges += g.open(x + 1, y) + g.open(x, y + 1);
          lowest = std::min(lowest, digit_height(g.var(x, y)));
        }
      // Connected with platforms - 1 adjacencies: a tree.
      const auto from_start = search(g, ip.start_x, ip.start_y, false);
      int connected = 0;
      for (int v : from_start) connected += v >= 0;
      CHECK(connected == platforms);
      CHECK(edges == platforms - 1);
      // In a tree the path is unique: its length is the BFS distance and, since each step goes down
      // one level, the height drop from the start to the goal.
      const int tree_distance = from_start[ip.goal_y * g.width + ip.goal_x];
      CHECK(ip.goal_path_length == tree_distance);
      CHECK(digit_height(g.var(ip.start_x, ip.start_y)) - digit_height(g.var(ip.goal_x, ip.goal_y)) == tree_distance);
      CHECK(lowest == 0);  // heights count down to the deepest platform
      // Walking only downhill from the start reaches every platform, by the same shortest paths.
      CHECK(search(g, ip.start_x, ip.start_y, true) == from_start);
      // From anywhere else the start can never be reached again.
      for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x)
          if (g.open(x, y) && !(x == ip.start_x && y == ip.start_y))
            REQUIRE(search(g, x, y, true)[ip.start_y * g.width + ip.start_x] == -1);
      // Dead ends: the goal and one end per placed branch (the start is the root, never counted).
      int leaves = 0;
      for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x)
          if (g.open(x, y) && degree(g, x, y) == 1 && !(x == ip.start_x && y == ip.start_y)) ++leaves;
      CHECK(degree(g, ip.goal_x, ip.goal_y) == 1);
      CHECK(leaves == ip.paths_placed);
      CHECK(g.count('P') == 1);
      CHECK(g.count('G') == 1);
    }
  }
}

TEST_CASE("irreversible path: the layout is a function of the generator's state", "[irreversible_path]") {
  cec::core::Rng a(77), b(77), c(78);
  const IrreversiblePath x = generate_irreversible_path(0.5, a), y = generate_irreversible_path(0.5, b);
  CHECK(x.grid.str() == y.grid.str());
  CHECK(x.goal_path_length == y.goal_path_length);
  CHECK(a.state() == b.state());
  bool differs = false;
  for (int i = 0; i < 5 && !differs; ++i) differs = generate_irreversible_path(0.5, c).grid.str() != x.grid.str();
  CHECK(differs);
}
