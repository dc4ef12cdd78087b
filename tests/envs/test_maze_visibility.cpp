// The occluded symbolic view: the cells the ego camera sees, against an exact geometric reference
// computed here (every column's ray intersected with every cell's square, no DDA), hand-made mazes
// (a wall hiding the goal, a corner, the field-of-view edge) checked against the RGB frame too, and
// the env's occluded observation.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "cec/core/yaml_bind.h"
#include "envs/maze/maze_env.h"
#include "envs/maze/renderer.h"

using namespace cec::envs::maze;

// Named: the test files of a folder share one unity translation unit.
namespace visibility_test {

constexpr int kH = 72, kW = 96;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Entry and exit parameters of the ray p + t d through the square [x, x+1] x [y, y+1] (slabs).
std::pair<double, double> slab(double px, double py, double dx, double dy, int x, int y) {
  double lo = -kInf, hi = kInf;
  auto axis = [&](double p, double d, double a) {
    if (d == 0) {
      if (p < a || p > a + 1) lo = kInf, hi = -kInf;
      return;
    }
    double t0 = (a - p) / d, t1 = (a + 1 - p) / d;
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0), hi = std::min(hi, t1);
  };
  axis(px, dx, x);
  axis(py, dy, y);
  return {lo, hi};
}

// Reference visibility of a grid world: for each of the kW columns of a 90 degree camera, the ray
// travels until it enters its first non-open cell (the nearest entry over all such cells); every
// cell whose square it crosses over a positive length before then, and that wall cell, is seen.
std::vector<uint8_t> reference_visible(const World& w, const Pose& p) {
  const TextGrid& g = w.grid;
  std::vector<uint8_t> seen(static_cast<size_t>(g.width) * g.height, 0);
  const double f = (kW / 2.0) / std::tan(M_PI / 4);
  const double fx = std::cos(p.heading), fy = std::sin(p.heading);
  seen[static_cast<size_t>(std::floor(p.y)) * g.width + static_cast<int>(std::floor(p.x))] = 1;
  for (int col = 0; col < kW; ++col) {
    const double s = (col + 0.5 - kW / 2.0) / f;
    const double dx = fx - s * fy, dy = fy + s * fx;
    double t_hit = kInf;
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        if (g.open(x, y)) continue;
        const auto [lo, hi] = slab(p.x, p.y, dx, dy, x, y);
        if (hi > std::max(lo, 0.0)) t_hit = std::min(t_hit, std::max(lo, 0.0));
      }
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        const auto [lo, hi] = slab(p.x, p.y, dx, dy, x, y);
        const double enter = std::max(lo, 0.0);
        if (hi > enter && enter <= t_hit) seen[static_cast<size_t>(y) * g.width + x] = 1;
      }
  }
  return seen;
}

bool seen_at(const World& w, const std::vector<uint8_t>& seen, int x, int y) {
  return seen[static_cast<size_t>(y) * w.grid.width + x] != 0;
}

int gold_pixels(const std::vector<uint8_t>& f) {
  int n = 0;
  for (int i = 0; i < kH * kW; ++i) n += f[i] == kGoalColour.r && f[kH * kW + i] == kGoalColour.g && f[2 * kH * kW + i] == kGoalColour.b;
  return n;
}

World grid_world(const std::string& entities) {
  World w;
  w.kind = WorldKind::kGrid;
  w.grid = TextGrid::parse(entities);
  return w;
}

}  // namespace visibility_test

using namespace visibility_test;

TEST_CASE("occluded view: the cells the camera sees equal the exact ray-square reference") {
  // Generated goal mazes at several sizes, random poses in open cells.
  std::mt19937 rng(3);
  int compared = 0;
  for (double rooms : {2.0, 4.0, 8.0}) {
    MazeEnvOptions o;
    o.task = "goal_maze";
    o.difficulty = rooms;
    o.observation = cec::envs::maze::ObservationMode::kSymbolic;
    MazeEnv env(o, "test");
    env.reset({static_cast<uint64_t>(rooms)});
    const World& w = env.world();
    Renderer r(kH, kW);
    std::vector<uint8_t> seen;
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < 40; ++k) {
      Pose p;
      do {
        p.x = u(rng) * w.grid.width;
        p.y = u(rng) * w.grid.height;
      } while (!w.grid.open(static_cast<int>(p.x), static_cast<int>(p.y)));
      p.heading = (u(rng) * 2 - 1) * M_PI;
      r.visible_cells(w, p, seen);
      INFO("rooms " << rooms << " pose " << p.x << "," << p.y << " heading " << p.heading);
      CHECK(seen == reference_visible(w, p));
      ++compared;
    }
  }
  CHECK(compared == 120);
}

TEST_CASE("occluded view: a wall hides the goal (no gold in the RGB frame, no goal plane)") {
  // A 7 x 5 room; agent at (1.5, 2.5) facing +x, goal at (4, 2).
  World w = grid_world("*******\n*     *\n*     *\n*     *\n*******\n");
  w.goal_x = 4, w.goal_y = 2;
  Renderer r(kH, kW);
  std::vector<uint8_t> seen, frame(3 * kH * kW), sym(kSymbolicChannels * 9 * 9);
  const Pose p{1.5, 2.5, 0.0, 0.0};
  auto goal_plane = [&] {
    int n = 0;
    for (int k = 0; k < 81; ++k) n += sym[2 * 81 + k];
    return n;
  };
  r.visible_cells(w, p, seen);
  r.render_rgb(w, p, frame.data());
  render_symbolic(w, p, 9, sym.data(), &seen);
  CHECK(seen_at(w, seen, 4, 2));
  CHECK(gold_pixels(frame) > 0);
  CHECK(goal_plane() == 1);
  // A pillar between the agent and the goal: the goal cell is unseen, and so is the cell behind.
  w.grid.at(3, 2) = '*';
  r.visible_cells(w, p, seen);
  r.render_rgb(w, p, frame.data());
  render_symbolic(w, p, 9, sym.data(), &seen);
  CHECK(seen_at(w, seen, 3, 2));  // the pillar's face is seen
  CHECK_FALSE(seen_at(w, seen, 4, 2));
  CHECK_FALSE(seen_at(w, seen, 5, 2));
  CHECK(gold_pixels(frame) == 0);
  CHECK(goal_plane() == 0);
  // The see-through view still shows it.
  render_symbolic(w, p, 9, sym.data());
  CHECK(goal_plane() == 1);
}

TEST_CASE("occluded view: around a corner and beyond the field of view nothing is seen") {
  // An L corridor: the agent in the vertical arm at (1.5, 1.5) facing down (+y, heading pi/2);
  // the horizontal arm turns right at row 4.
  World w = grid_world("*****\n* ***\n* ***\n* ***\n*   *\n*****\n");
  Renderer r(kH, kW);
  std::vector<uint8_t> seen;
  r.visible_cells(w, Pose{1.5, 1.5, M_PI / 2, 0.0}, seen);
  CHECK(seen_at(w, seen, 1, 2));
  CHECK(seen_at(w, seen, 1, 4));  // the corner cell straight ahead
  CHECK(seen_at(w, seen, 1, 5));  // the wall behind it
  // The arm's far cell (3, 4) is hidden behind the corridor's wall (2, 3): rays to it pass there.
  CHECK_FALSE(seen_at(w, seen, 3, 4));
  // Field of view: in an open room facing +x, a cell straight to the side (90 degrees) or behind is
  // outside the 90 degree camera; one 30 degrees off the axis is inside.
  World room = grid_world("*********\n*       *\n*       *\n*       *\n*       *\n*       *\n*********\n");
  r.visible_cells(room, Pose{3.5, 3.5, 0.0, 0.0}, seen);
  CHECK_FALSE(seen_at(room, seen, 3, 1));  // 2 cells to the side
  CHECK_FALSE(seen_at(room, seen, 1, 3));  // behind
  CHECK(seen_at(room, seen, 6, 2));       // atan(1.5 / 2.5) = 31 degrees
  CHECK(seen_at(room, seen, 3, 3));       // the agent's own cell
  // Rotated by the heading: facing +y the side cell becomes visible ahead.
  r.visible_cells(room, Pose{3.5, 3.5, M_PI / 2, 0.0}, seen);
  CHECK(seen_at(room, seen, 3, 5));
  CHECK_FALSE(seen_at(room, seen, 6, 3));
}

TEST_CASE("occluded view: unseen cells carry the unseen value, the env emits the occluded grid") {
  MazeEnvOptions o;
  o.task = "goal_maze";
  o.difficulty = 4;
  o.observation = cec::envs::maze::ObservationMode::kSymbolic;
  o.symbolic_view = cec::envs::maze::SymbolicView::kOccluded;
  MazeEnv occluded(o, "test");
  o.symbolic_view = cec::envs::maze::SymbolicView::kSeeThrough;
  MazeEnv through(o, "test");
  const auto& a = occluded.reset({11});
  const auto& b = through.reset({11});
  REQUIRE(occluded.pose().x == through.pose().x);
  const int S = 9, P = S * S;
  const uint8_t* oa = a.data(0);
  const uint8_t* ob = b.data(0);
  // What the env computes is render_symbolic over Renderer::visible_cells of its camera.
  Renderer r(72, 96);
  std::vector<uint8_t> seen, expect(kSymbolicChannels * P);
  r.visible_cells(occluded.world(), occluded.pose(), seen);
  render_symbolic(occluded.world(), occluded.pose(), S, expect.data(), &seen);
  CHECK(std::equal(expect.begin(), expect.end(), oa));
  int unseen = 0, same = 0;
  for (int k = 0; k < P; ++k) {
    if (oa[k] == kUnseen) {
      ++unseen;
      CHECK(oa[P + k] == 0);
      CHECK(oa[2 * P + k] == 0);
      CHECK(oa[3 * P + k] == 128);
    } else {
      same += oa[k] == ob[k] && oa[P + k] == ob[P + k];
    }
  }
  CHECK(unseen > 0);            // a 90 degree camera never sees the whole 9 x 9 window
  CHECK(unseen + same == P);    // seen cells hold the see-through values
  CHECK(oa[(S / 2) * S + S / 2] != kUnseen);  // the agent's cell
  // A view by another name is refused where the config is read, listing the names.
  CHECK_THROWS_WITH(cec::config::from_yaml(YAML::Load("symbolic_view: x-ray\n"), o, "env", "cfg.yaml"),
                    Catch::Contains("cfg.yaml") && Catch::Contains("'env.symbolic_view'") &&
                        Catch::Contains("one of: see_through, occluded") && Catch::Contains("x-ray"));
}

TEST_CASE("occluded view on the arena and the sky maze: the field of view, platforms that paint") {
  for (const char* task : {"watermaze", "irreversible_path"}) {
    MazeEnvOptions o;
    o.task = task;
    o.observation = cec::envs::maze::ObservationMode::kRgbSymbolic;
    o.symbolic_view = cec::envs::maze::SymbolicView::kOccluded;
    MazeEnv env(o, "test");
    env.reset({5});
    Renderer r(72, 96);
    std::vector<uint8_t> seen;
    r.visible_cells(env.world(), env.pose(), seen);
    const auto& g = env.world().grid;
    // Behind the agent (1.5 cells back) is outside the field of view.
    const double bx = env.pose().x - 1.5 * std::cos(env.pose().heading);
    const double by = env.pose().y - 1.5 * std::sin(env.pose().heading);
    INFO(task);
    if (g.inside(static_cast<int>(bx), static_cast<int>(by)))
      CHECK_FALSE(seen_at(env.world(), seen, static_cast<int>(bx), static_cast<int>(by)));
    // Something ahead is seen: 2 cells straight ahead.
    const double fx = env.pose().x + 0.9 * std::cos(env.pose().heading);
    const double fy = env.pose().y + 0.9 * std::sin(env.pose().heading);
    if (g.inside(static_cast<int>(fx), static_cast<int>(fy)) && g.open(static_cast<int>(fx), static_cast<int>(fy)))
      CHECK(seen_at(env.world(), seen, static_cast<int>(fx), static_cast<int>(fy)));
    int n = 0;
    for (auto v : seen) n += v;
    CHECK(n > 1);
  }
}
