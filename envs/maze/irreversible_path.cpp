// Irreversible Path generation: a goal path of bounded detour plus dead-end branches, as a tree.
#include "envs/maze/irreversible_path.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <vector>

#include "cec/core/error.h"

namespace cec::envs::maze {

namespace {

struct Layout {
  int n;
  std::vector<int> parent;  // -2: no platform; -1: root (start)
  bool used(int x, int y) const { return x >= 0 && y >= 0 && x < n && y < n && parent[y * n + x] != -2; }
  // A new cell may touch only its own parent, so the platforms stay a tree.
  bool free_next_to(int x, int y, int from) const {
    if (x < 0 || y < 0 || x >= n || y >= n || used(x, y)) return false;
    for (auto [dx, dy] : kDirs) {
      const int nx = x + dx, ny = y + dy;
      if (used(nx, ny) && ny * n + nx != from) return false;
    }
    return true;
  }
};

// Depth-first search for a non-touching path from `from` to the goal of length <= budget.
bool goal_walk(Layout& l, int x, int y, int gx, int gy, int budget, core::Rng& rng, std::vector<int>& path,
               int& expansions) {
  if (x == gx && y == gy) return true;
  if (++expansions > 20000) return false;
  std::array<int, 4> order{0, 1, 2, 3};
  for (int i = 3; i > 0; --i) std::swap(order[i], order[rng.uniform_int(0, i)]);
  for (int d : order) {
    const int nx = x + kDirs[d][0], ny = y + kDirs[d][1];
    if (std::abs(nx - gx) + std::abs(ny - gy) > budget - 1) continue;
    if (!l.free_next_to(nx, ny, y * l.n + x)) continue;
    // The goal itself may touch path cells only through its parent as well.
    l.parent[ny * l.n + nx] = y * l.n + x;
    path.push_back(ny * l.n + nx);
    if (goal_walk(l, nx, ny, gx, gy, budget - 1, rng, path, expansions)) return true;
    path.pop_back();
    l.parent[ny * l.n + nx] = -2;
  }
  return false;
}

}  // namespace

IrreversiblePathParams IrreversiblePathParams::from_difficulty(double d) {
  IrreversiblePathParams p;
  p.size = 4 + static_cast<int>(std::floor(6 * d + 0.5));
  p.paths = 1 + static_cast<int>(std::floor(7 * d + 0.5));
  p.max_extra_steps = static_cast<int>(std::floor(p.size * (0.3 + d)));
  return p;
}

char height_digit(int h) {
  static const char* kDigits = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";
  check(h >= 0 && h < 62, "height_digit: height out of range");
  return kDigits[h];
}

int digit_height(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'Z') return 10 + (c - 'A');
  if (c >= 'a' && c <= 'z') return 36 + (c - 'a');
  return -1;
}

IrreversiblePath generate_irreversible_path(double difficulty, core::Rng& rng) {
  const auto p = IrreversiblePathParams::from_difficulty(difficulty);
  const int n = p.size, third = std::max(1, n / 3);
  Layout l{n, {}};
  std::vector<int> path;
  int sx = 0, sy = 0, gx = 0, gy = 0;
  for (int attempt = 0;; ++attempt) {
    l.parent.assign(static_cast<size_t>(n) * n, -2);
    sx = static_cast<int>(rng.uniform_int(0, n - 1));
    sy = static_cast<int>(rng.uniform_int(0, third - 1));
    gx = static_cast<int>(rng.uniform_int(0, n - 1));
    gy = static_cast<int>(rng.uniform_int(n - third, n - 1));
    const int manhattan = std::abs(gx - sx) + std::abs(gy - sy);
    // A random detour in [0, max_extra]; later attempts fall back towards the direct route.
    const int extra = attempt < 20 ? static_cast<int>(rng.uniform_int(0, p.max_extra_steps)) : 0;
    l.parent[sy * n + sx] = -1;
    path.assign(1, sy * n + sx);
    int expansions = 0;
    if (goal_walk(l, sx, sy, gx, gy, manhattan + extra, rng, path, expansions)) break;
    check(attempt < 200, "generate_irreversible_path: no goal path found");
  }

  // Dead-end branches: random non-touching walks leaving the goal path (never from the goal).
  IrreversiblePath out;
  out.paths_placed = 1;
  const int goal_len = static_cast<int>(path.size()) - 1;
  for (int b = 1; b < p.paths; ++b) {
    bool placed = false;
    for (int attempt = 0; attempt < 40 && !placed; ++attempt) {
      const int from_i = static_cast<int>(rng.uniform_int(0, std::max(0, goal_len - 1)));
      int cur = path[from_i];
      const int want = static_cast<int>(rng.uniform_int(2, std::max(2, goal_len - from_i + p.max_extra_steps / 2)));
      std::vector<int> branch;
      for (int s = 0; s < want; ++s) {
        const int x = cur % n, y = cur / n;
        int options[4], k = 0;
        for (int d = 0; d < 4; ++d) {
          const int nx = x + kDirs[d][0], ny = y + kDirs[d][1];
          if (!(nx == gx && ny == gy) && l.free_next_to(nx, ny, cur)) options[k++] = d;
        }
        if (k == 0) break;
        const int d = options[rng.uniform_int(0, k - 1)];
        const int next = (y + kDirs[d][1]) * n + x + kDirs[d][0];
        l.parent[next] = cur;
        branch.push_back(next);
        cur = next;
      }
      if (static_cast<int>(branch.size()) >= 2) {
        placed = true;
      } else {
        for (int c : branch) l.parent[c] = -2;
      }
    }
    out.paths_placed += placed;
  }

  // Depth from the start along the tree; heights count down from the deepest cell.
  std::vector<int> depth(static_cast<size_t>(n) * n, -1);
  std::function<int(int)> depth_of = [&](int c) -> int {
    if (depth[c] >= 0) return depth[c];
    return depth[c] = l.parent[c] == -1 ? 0 : depth_of(l.parent[c]) + 1;
  };
  int max_depth = 0;
  for (int c = 0; c < n * n; ++c)
    if (l.parent[c] != -2) max_depth = std::max(max_depth, depth_of(c));
  check(max_depth < 62, "generate_irreversible_path: path deeper than the height digits allow");

  out.grid = TextGrid(n, n);
  for (int c = 0; c < n * n; ++c) {
    if (l.parent[c] == -2) continue;
    out.grid.at(c % n, c / n) = kFloor;
    out.grid.var(c % n, c / n) = height_digit(max_depth - depth[c]);
  }
  out.grid.at(sx, sy) = kSpawn;
  out.grid.at(gx, gy) = kGoal;
  out.start_x = sx, out.start_y = sy, out.goal_x = gx, out.goal_y = gy;
  out.goal_path_length = goal_len;
  return out;
}

}  // namespace cec::envs::maze
