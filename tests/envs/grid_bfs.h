// An independent breadth-first search over a TextGrid, for the tests that check the maze code
// (generator, Irreversible Path) against it: step counts from (x0, y0), -1 where unreachable.
// `allowed(x, y, nx, ny)` says whether one step from a cell to a 4-neighbour is a move.
#pragma once
#include <deque>
#include <vector>

#include "envs/maze/text_grid.h"

namespace cec::envs::maze::test {

template <class Allowed>
std::vector<int> grid_bfs(const TextGrid& g, int x0, int y0, Allowed allowed) {
  std::vector<int> d(g.entities.size(), -1);
  std::deque<int> q{y0 * g.width + x0};
  d[q.front()] = 0;
  while (!q.empty()) {
    const int c = q.front();
    q.pop_front();
    const int x = c % g.width, y = c / g.width;
    const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
    for (const auto& n : nb) {
      if (!g.inside(n[0], n[1]) || d[n[1] * g.width + n[0]] >= 0 || !allowed(x, y, n[0], n[1])) continue;
      d[n[1] * g.width + n[0]] = d[c] + 1;
      q.push_back(n[1] * g.width + n[0]);
    }
  }
  return d;
}

}  // namespace cec::envs::maze::test
