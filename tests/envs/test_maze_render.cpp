// Ray-cast frames against the camera model computed here independently: wall colour over the
// expected rows at known distances, goal in line of sight, arena cues, platforms, symbolic view.
#include <catch2/catch.hpp>

#include <cmath>

#include "envs/maze/maze_env.h"
#include "envs/maze/renderer.h"

using namespace cec::envs::maze;

namespace {

constexpr int H = 72, W = 96;

// A 7 x 5 room: region 'A' everywhere, walls around.
World box_world(Rgb colour) {
  World w;
  w.kind = WorldKind::kGrid;
  w.grid = TextGrid::parse("*******\n*     *\n*     *\n*     *\n*******\n",
                           ".......\n.AAAAA.\n.AAAAA.\n.AAAAA.\n.......\n");
  w.palette[0] = colour;
  return w;
}

Rgb pixel(const std::vector<uint8_t>& f, int y, int x) {
  return {f[y * W + x], f[H * W + y * W + x], f[2 * H * W + y * W + x]};
}

Rgb scaled(Rgb c, double s) {
  auto u = [&](uint8_t v) { return static_cast<uint8_t>(std::clamp(v * s + 0.5, 0.0, 255.0)); };
  return {u(c.r), u(c.g), u(c.b)};
}

// Rows of column x showing `c` (lit or dark texel).
int rows_of(const std::vector<uint8_t>& f, int x, Rgb c, int* first = nullptr) {
  int n = 0;
  for (int y = 0; y < H; ++y) {
    const Rgb p = pixel(f, y, x);
    if (p == c || p == scaled(c, 0.8)) {
      if (n == 0 && first) *first = y;
      ++n;
    }
  }
  return n;
}

}  // namespace

TEST_CASE("render: a wall of known colour at a known distance covers the projected rows") {
  const Rgb red{200, 30, 30};
  World w = box_world(red);
  Renderer r(H, W);  // 90 degree horizontal field of view
  std::vector<uint8_t> frame(3 * H * W);
  // Pinhole camera, computed here: f = (W/2)/tan(45 deg); a wall of height 1 seen from eye height
  // 0.5 at perpendicular distance d spans [H/2 - 0.5 f/d, H/2 + 0.5 f/d) in row centres.
  const double f = (W / 2.0) / std::tan(M_PI / 4);
  for (double x0 : {1.5, 3.0, 4.5, 5.2}) {
    const double d = 6.0 - x0;  // facing +x, the east wall face is at x = 6
    Pose p{x0, 2.5, 0.0, 0.0};
    r.render_rgb(w, p, frame.data());
    const double top = H / 2.0 - 0.5 * f / d, bottom = H / 2.0 + 0.5 * f / d;
    int expected = 0, expected_first = -1;
    for (int y = 0; y < H; ++y)
      if (y + 0.5 >= top && y + 0.5 < bottom) {
        if (expected_first < 0) expected_first = y;
        ++expected;
      }
    INFO("distance " << d << " expected rows " << expected);
    // Columns whose ray meets the east wall (|lateral offset| < 1.4 of the 1.5 to either side):
    // a flat wall facing the camera has the same span in each of them.
    for (int x = 0; x < W; ++x) {
      if (std::abs((x + 0.5 - W / 2.0) / f * d) >= 1.4) continue;
      int first = -1;
      CHECK(rows_of(frame, x, red, &first) == expected);
      CHECK(first == expected_first);
      CHECK(pixel(frame, 0, x) == kCeiling);
      CHECK(pixel(frame, H - 1, x) == (expected < H ? kFloorColour : pixel(frame, H - 1, x)));
    }
  }
  // Faces across y are darker by the documented factor: facing +y from y = 1.5, wall at y = 4.
  r.render_rgb(w, Pose{3.5, 1.5, M_PI / 2, 0.0}, frame.data());
  int expected = 0;
  for (int y = 0; y < H; ++y) expected += (y + 0.5 >= H / 2.0 - 0.5 * f / 2.5 && y + 0.5 < H / 2.0 + 0.5 * f / 2.5);
  CHECK(rows_of(frame, 48, scaled(red, kYFaceShade)) == expected);
}

TEST_CASE("render: looking up moves the horizon down by f tan(pitch)") {
  const Rgb blue{20, 40, 220};
  World w = box_world(blue);
  Renderer r(H, W);
  std::vector<uint8_t> frame(3 * H * W);
  const double f = W / 2.0, pitch = 10 * M_PI / 180, d = 4.0;
  r.render_rgb(w, Pose{2.0, 2.5, 0.0, pitch}, frame.data());
  const double horizon = H / 2.0 + f * std::tan(pitch);
  int expected = 0, expected_first = -1;
  for (int y = 0; y < H; ++y)
    if (y + 0.5 >= horizon - 0.5 * f / d && y + 0.5 < horizon + 0.5 * f / d) {
      if (expected_first < 0) expected_first = y;
      ++expected;
    }
  int first = -1;
  CHECK(rows_of(frame, 48, blue, &first) == expected);
  CHECK(first == expected_first);
}

TEST_CASE("render: the goal is visible in line of sight and hidden behind a wall") {
  World w = box_world({60, 60, 160});
  w.goal_x = 4, w.goal_y = 2;
  Renderer r(H, W);
  std::vector<uint8_t> frame(3 * H * W);
  auto gold_pixels = [&] {
    int n = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) n += pixel(frame, y, x) == kGoalColour;
    return n;
  };
  r.render_rgb(w, Pose{1.5, 2.5, 0.0, 0.0}, frame.data());
  const int visible = gold_pixels();
  // The goal box, 0.5 wide at depth 3: f * 0.5 / 3 = 8 columns.
  CHECK(visible > 0);
  CHECK(rows_of(frame, 48, kGoalColour) > 0);
  r.render_rgb(w, Pose{1.5, 2.5, M_PI, 0.0}, frame.data());  // facing away
  CHECK(gold_pixels() == 0);
  w.grid.at(3, 2) = '*';  // a pillar between agent and goal
  r.render_rgb(w, Pose{1.5, 2.5, 0.0, 0.0}, frame.data());
  CHECK(gold_pixels() == 0);
}

TEST_CASE("render: watermaze wall cues differ by direction and the platform stays hidden") {
  MazeEnvOptions o;
  o.task = "watermaze";
  o.difficulty = 150;
  MazeEnv env(o, "test");
  env.reset({0});
  const World& w = env.world();
  Renderer r(H, W);
  std::vector<uint8_t> frame(3 * H * W);
  // From the centre, facing angle a, the centre column sees the cue of sector floor((a + pi)/(pi/4)).
  for (int s = 0; s < 8; ++s) {
    const double a = -M_PI + (s + 0.5) * M_PI / 4;
    r.render_rgb(w, Pose{w.arena_cx, w.arena_cy, a, 0.0}, frame.data());
    CHECK(rows_of(frame, 48, w.palette[s]) > 0);
    for (int other = 0; other < 8; ++other)
      if (other != s) CHECK(rows_of(frame, 48, w.palette[other]) == 0);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) REQUIRE_FALSE(pixel(frame, y, x) == kGoalColour);
  }
}

TEST_CASE("render: irreversible path shows platforms below and sky above") {
  MazeEnvOptions o;
  o.task = "irreversible_path";
  o.difficulty = 0.5;
  MazeEnv env(o, "test");
  env.reset({2});
  const World& w = env.world();
  Renderer r(H, W);
  std::vector<uint8_t> frame(3 * H * W);
  r.render_rgb(w, env.pose(), frame.data());
  int sky = 0, platform = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const Rgb p = pixel(frame, y, x);
      if (p == kSky) {
        CHECK(y + 0.5 < H / 2.0);
        ++sky;
      }
      if (!(p == kSky) && !(p == kVoid)) ++platform;
    }
  CHECK(sky > 0);
  CHECK(platform > 0);
  // Looking down 40 degrees from the centre of its platform, the bottom row (centre H - 0.5) sees
  // its own level at depth eye * f / (H - 0.5 - horizon) < 0.5 cells: the agent's own platform top.
  Pose down = env.pose();
  down.pitch = -40 * M_PI / 180;
  const double f = W / 2.0, horizon = H / 2.0 + f * std::tan(down.pitch);
  REQUIRE(w.eye_height * f / (H - 0.5 - horizon) < 0.5);
  r.render_rgb(w, down, frame.data());
  const int cx = static_cast<int>(down.x), cy = static_cast<int>(down.y);
  Rgb own = w.palette[w.cell_height(cx, cy) % 16];
  if ((cx + cy) & 1) own = shade(own, kTexelShade);
  CHECK(pixel(frame, H - 1, 48) == own);
}

TEST_CASE("symbolic view: egocentric cells sample the grid around the agent") {
  World w = box_world({1, 2, 3});
  w.goal_x = 4, w.goal_y = 1;
  const int S = 5;
  std::vector<uint8_t> sym(kSymbolicChannels * S * S);
  for (double heading : {0.0, M_PI / 2, M_PI, -M_PI / 2}) {
    const Pose p{3.5, 2.5, heading, 0.0};
    render_symbolic(w, p, S, sym.data());
    const double fx = std::cos(heading), fy = std::sin(heading);
    for (int i = 0; i < S; ++i)
      for (int j = 0; j < S; ++j) {
        // Row i is (2 - i) cells ahead, column j is (j - 2) cells to the right (right = (-fy, fx)).
        const int cx = static_cast<int>(std::floor(p.x + fx * (2 - i) - fy * (j - 2)));
        const int cy = static_cast<int>(std::floor(p.y + fy * (2 - i) + fx * (j - 2)));
        const int k = i * S + j;
        INFO("heading " << heading << " cell " << i << "," << j);
        CHECK(sym[k] == (w.grid.open(cx, cy) ? 0 : 1));
        CHECK(sym[S * S + k] == (w.grid.var(cx, cy) == 'A' ? 1 : 0));
        CHECK(sym[2 * S * S + k] == (cx == 4 && cy == 1 ? 1 : 0));
      }
  }
}
