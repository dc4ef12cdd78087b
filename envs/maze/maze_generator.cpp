// Maze generation: room placement, backtracking corridors, spanning connections, simplification.
#include "envs/maze/maze_generator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <numeric>

#include "cec/core/error.h"

namespace cec::envs::maze {

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) { return parent[a] == a ? a : parent[a] = find(parent[a]); }
  bool unite(int a, int b) {
    a = find(a), b = find(b);
    if (a == b) return false;
    parent[a] = b;
    return true;
  }
};

bool place_rooms(int side, int n, int size, core::Rng& rng, std::vector<Room>& rooms) {
  rooms.clear();
  const int slots = (side - size - 1) / 2 + 1;  // odd top-left positions 1, 3, ...
  if (slots <= 0) return false;
  for (int attempt = 0; attempt < 400 * n && static_cast<int>(rooms.size()) < n; ++attempt) {
    Room r{1 + 2 * static_cast<int>(rng.uniform_int(0, slots - 1)),
           1 + 2 * static_cast<int>(rng.uniform_int(0, slots - 1)), size, size};
    if (r.x + size > side - 1 || r.y + size > side - 1) continue;
    bool clash = false;
    for (const auto& o : rooms)  // keep at least one wall cell between rooms
      if (r.x <= o.x + o.w && o.x <= r.x + r.w && r.y <= o.y + o.h && o.y <= r.y + r.h) clash = true;
    if (!clash) rooms.push_back(r);
  }
  return static_cast<int>(rooms.size()) == n;
}

int room_at(const std::vector<Room>& rooms, int x, int y) {
  for (size_t i = 0; i < rooms.size(); ++i)
    if (rooms[i].contains(x, y)) return static_cast<int>(i);
  return -1;
}

// Fills non-room open cells that have at most one open neighbour, until none is left.
void remove_dead_ends(TextGrid& g, const std::vector<int>& room_of) {
  std::vector<int> queue;
  auto degree = [&](int x, int y) {
    int d = 0;
    for (auto [dx, dy] : kDirs) d += g.open(x + dx, y + dy);
    return d;
  };
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if (g.open(x, y) && room_of[y * g.width + x] < 0 && degree(x, y) <= 1) queue.push_back(y * g.width + x);
  while (!queue.empty()) {
    const int c = queue.back();
    queue.pop_back();
    const int x = c % g.width, y = c / g.width;
    if (!g.open(x, y) || degree(x, y) > 1) continue;
    g.at(x, y) = kWall;
    for (auto [dx, dy] : kDirs) {
      const int nx = x + dx, ny = y + dy;
      if (g.open(nx, ny) && room_of[ny * g.width + nx] < 0 && degree(nx, ny) <= 1) queue.push_back(ny * g.width + nx);
    }
  }
}

// Replaces corridor U-bends A-B-C-D (B, C corridor lattice cells of degree 2, A and D lattice
// neighbours with a wall between them) by the direct connection A-D.
bool remove_one_u_bend(TextGrid& g, const std::vector<int>& room_of) {
  auto corridor = [&](int x, int y) { return g.open(x, y) && room_of[y * g.width + x] < 0; };
  auto degree = [&](int x, int y) {
    int d = 0;
    for (auto [dx, dy] : kDirs) d += g.open(x + dx, y + dy);
    return d;
  };
  for (int by = 1; by < g.height; by += 2)
    for (int bx = 1; bx < g.width; bx += 2) {
      if (!corridor(bx, by) || degree(bx, by) != 2) continue;
      for (auto [ux, uy] : kDirs) {  // B -> C
        const int cx = bx + 2 * ux, cy = by + 2 * uy;
        if (!g.open(bx + ux, by + uy) || !corridor(cx, cy) || degree(cx, cy) != 2) continue;
        for (auto [ex, ey] : kDirs) {  // B -> A and C -> D, perpendicular to B -> C
          if (ex * ux + ey * uy != 0) continue;
          const int ax = bx + 2 * ex, ay = by + 2 * ey, dx = cx + 2 * ex, dy = cy + 2 * ey;
          if (!g.open(bx + ex, by + ey) || !g.open(cx + ex, cy + ey)) continue;
          // The joints must be plain corridor too: a door opening off one would be cut away.
          if (degree(bx + ux, by + uy) != 2 || degree(bx + ex, by + ey) != 2 || degree(cx + ex, cy + ey) != 2) continue;
          if (!g.open(ax, ay) || !g.open(dx, dy)) continue;
          const int jx = ax + ux, jy = ay + uy;  // the wall between A and D
          if (g.at(jx, jy) != kWall || room_of[jy * g.width + jx] >= 0) continue;
          for (auto [px, py] : {std::array<int, 2>{bx, by}, {cx, cy}, {bx + ux, by + uy}, {bx + ex, by + ey},
                                std::array<int, 2>{cx + ex, cy + ey}})
            g.at(px, py) = kWall;
          g.at(jx, jy) = kFloor;
          return true;
        }
      }
    }
  return false;
}

}  // namespace

char region_letter(int i) {
  static const char* kLetters = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";
  return kLetters[i % 52];
}

int region_index(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return 26 + (c - 'a');
  return -1;
}

int maze_side_for_rooms(int rooms, int room_size) {
  const double pitch = room_size + 1;
  int side = static_cast<int>(std::ceil(std::sqrt(rooms * pitch * pitch * 2.0))) + 1;
  if (side % 2 == 0) ++side;
  // Smallest maze that holds one room with a wall around it; below 5 rooms every count gets its
  // own size (1: 7, 2: 9, 3: 11, 4: 13), so the levels of a small ladder are distinct mazes.
  return std::max(side, room_size + 4);
}

GeneratedMaze generate_maze(const MazeGenOptions& o, core::Rng& rng) {
  check(o.rooms >= 1, "generate_maze: rooms must be >= 1");
  check(o.room_size >= 1 && o.room_size % 2 == 1, "generate_maze: room_size must be odd");
  int side = o.side > 0 ? o.side : maze_side_for_rooms(o.rooms, o.room_size);
  check(side % 2 == 1, "generate_maze: side must be odd");
  std::vector<Room> rooms;
  for (int tries = 0; !place_rooms(side, o.rooms, o.room_size, rng, rooms); ++tries)
    if (tries % 4 == 3) side += 2;  // crowded: grow the maze rather than fail

  GeneratedMaze m;
  TextGrid& g = m.grid;
  g = TextGrid(side, side);
  std::vector<int> room_of(static_cast<size_t>(side) * side, -1);
  for (size_t i = 0; i < rooms.size(); ++i) {
    rooms[i].region = region_letter(static_cast<int>(i));
    for (int y = rooms[i].y; y < rooms[i].y + rooms[i].h; ++y)
      for (int x = rooms[i].x; x < rooms[i].x + rooms[i].w; ++x) {
        g.at(x, y) = kFloor;
        room_of[y * side + x] = static_cast<int>(i);
      }
  }

  // Corridors: recursive backtracking over the odd lattice outside rooms, a forest of trees.
  std::vector<char> visited(static_cast<size_t>(side) * side, 0);
  std::vector<std::array<int, 2>> stack;
  for (int sy = 1; sy < side - 1; sy += 2)
    for (int sx = 1; sx < side - 1; sx += 2) {
      if (visited[sy * side + sx] || room_of[sy * side + sx] >= 0) continue;
      visited[sy * side + sx] = 1;
      g.at(sx, sy) = kFloor;
      stack.push_back({sx, sy});
      while (!stack.empty()) {
        const auto [x, y] = stack.back();
        int options[4], n = 0;
        for (int d = 0; d < 4; ++d) {
          const int nx = x + 2 * kDirs[d][0], ny = y + 2 * kDirs[d][1];
          if (nx < 1 || ny < 1 || nx >= side - 1 || ny >= side - 1) continue;
          if (visited[ny * side + nx] || room_of[ny * side + nx] >= 0) continue;
          options[n++] = d;
        }
        if (n == 0) {
          stack.pop_back();
          continue;
        }
        const int d = options[rng.uniform_int(0, n - 1)];
        const int nx = x + 2 * kDirs[d][0], ny = y + 2 * kDirs[d][1];
        g.at(x + kDirs[d][0], y + kDirs[d][1]) = kFloor;
        g.at(nx, ny) = kFloor;
        visited[ny * side + nx] = 1;
        stack.push_back({nx, ny});
      }
    }

  // Label regions (each room, each corridor tree) and join them with a random spanning tree of
  // connectors (wall cells between two open cells of different regions), plus optional extras.
  std::vector<int> comp(static_cast<size_t>(side) * side, -1);
  int ncomp = 0;
  for (int c0 = 0; c0 < side * side; ++c0) {
    if (comp[c0] >= 0 || !g.open(c0 % side, c0 / side)) continue;
    std::vector<int> todo{c0};
    comp[c0] = ncomp;
    while (!todo.empty()) {
      const int c = todo.back();
      todo.pop_back();
      for (auto [dx, dy] : kDirs) {
        const int nx = c % side + dx, ny = c / side + dy;
        if (g.open(nx, ny) && comp[ny * side + nx] < 0) {
          comp[ny * side + nx] = ncomp;
          todo.push_back(ny * side + nx);
        }
      }
    }
    ++ncomp;
  }
  struct Connector {
    int x, y, a, b;
  };
  std::vector<Connector> connectors;
  for (int y = 1; y < side - 1; ++y)
    for (int x = 1; x < side - 1; ++x) {
      if (g.at(x, y) != kWall || room_of[y * side + x] >= 0) continue;
      for (auto [dx, dy] : {std::array<int, 2>{1, 0}, std::array<int, 2>{0, 1}}) {
        if (!g.open(x - dx, y - dy) || !g.open(x + dx, y + dy)) continue;
        const int a = comp[(y - dy) * side + x - dx], b = comp[(y + dy) * side + x + dx];
        if (a != b) connectors.push_back({x, y, a, b});
      }
    }
  core::shuffle(connectors, rng);
  UnionFind uf(ncomp);
  for (const auto& c : connectors) {
    if (uf.unite(c.a, c.b) || rng.bernoulli(o.extra_connection_probability)) g.at(c.x, c.y) = kFloor;
  }

  remove_dead_ends(g, room_of);
  while (remove_one_u_bend(g, room_of)) remove_dead_ends(g, room_of);

  // Doors: open cells outside rooms that touch a room. Regions of corridor segments: the
  // components of corridor cells with the doors taken out.
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      if (!g.open(x, y) || room_of[y * side + x] >= 0) continue;
      for (auto [dx, dy] : kDirs) {
        const int nx = x + dx, ny = y + dy;
        if (g.inside(nx, ny) && room_of[ny * side + nx] >= 0) {
          g.at(x, y) = kDoor;
          g.var(x, y) = rooms[room_of[ny * side + nx]].region;
        }
      }
    }
  int next_region = static_cast<int>(rooms.size());
  for (int c0 = 0; c0 < side * side; ++c0) {
    const int x0 = c0 % side, y0 = c0 / side;
    if (g.at(x0, y0) != kFloor || room_of[c0] >= 0 || g.var(x0, y0) != kNoVariation) continue;
    // Breadth-first flood of at most kSegmentCells cells, so that long corridors change colour
    // along the way and places stay distinguishable.
    constexpr int kSegmentCells = 10;
    const char letter = region_letter(next_region++);
    std::deque<int> todo{c0};
    g.var(x0, y0) = letter;
    int size = 1;
    while (!todo.empty()) {
      const int c = todo.front();
      todo.pop_front();
      for (auto [dx, dy] : kDirs) {
        const int nx = c % side + dx, ny = c / side + dy;
        if (size < kSegmentCells && g.at(nx, ny) == kFloor && room_of[ny * side + nx] < 0 && g.var(nx, ny) == kNoVariation) {
          ++size;
          g.var(nx, ny) = letter;
          todo.push_back(ny * side + nx);
        }
      }
    }
  }
  for (const auto& r : rooms) {
    std::vector<int> cells(static_cast<size_t>(r.w) * r.h);
    std::iota(cells.begin(), cells.end(), 0);
    core::shuffle(cells, rng);
    for (int y = r.y; y < r.y + r.h; ++y)
      for (int x = r.x; x < r.x + r.w; ++x) g.var(x, y) = r.region;
    g.at(r.x + cells[0] % r.w, r.y + cells[0] / r.w) = kGoal;
    if (cells.size() > 1) g.at(r.x + cells[1] % r.w, r.y + cells[1] / r.w) = kSpawn;
  }
  m.rooms = std::move(rooms);
  return m;
}

}  // namespace cec::envs::maze
