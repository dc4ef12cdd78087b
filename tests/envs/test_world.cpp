// The maze worlds' dynamics (envs/maze/world.h) on hand-made scenes, against positions worked out
// by hand: motion in the agent's frame, wall stops and sliding, closed doors, the round arena wall,
// step-down-only platforms, heading wrap, pitch clamp and the goal tests.
#include <catch2/catch.hpp>

#include <cmath>

#include "envs/maze/world.h"

using namespace cec::envs::maze;

namespace {

constexpr double kEps = 1e-6;  // the dynamics stop a body this far short of a solid cell

// A 5x5 room: open cells x, y in [1, 3], walls around; goal cell (3, 1).
World room() {
  World w;
  w.kind = WorldKind::kGrid;
  w.grid = TextGrid::parse("*****\n*  G*\n*   *\n*   *\n*****\n");
  w.goal_x = 3, w.goal_y = 1;
  return w;
}

}  // namespace

TEST_CASE("world: forward, strafe and turns move in the agent's frame (y down, right = +heading)", "[world]") {
  const World w = room();
  Pose p{2.5, 2.5, 0, 0};
  apply_motion(w, p, {0.3, 0, 0, 0});
  CHECK(p.x == Approx(2.8));
  CHECK(p.y == Approx(2.5));
  apply_motion(w, p, {0, 0.2, 0, 0});  // strafe right while facing +x: +y
  CHECK(p.x == Approx(2.8));
  CHECK(p.y == Approx(2.7));
  // Turn first, then move: a quarter turn right faces +y; forward then goes down, right goes -x.
  apply_motion(w, p, {0.3, 0, M_PI / 2, 0});
  CHECK(p.heading == Approx(M_PI / 2));
  CHECK(p.x == Approx(2.8));
  CHECK(p.y == Approx(3.0));
  apply_motion(w, p, {0, 0.2, 0, 0});
  CHECK(p.x == Approx(2.6));
  CHECK(p.y == Approx(3.0));
  // 45 degrees: both axes by 0.3 / sqrt(2).
  Pose d{1.5, 1.5, M_PI / 4, 0};
  apply_motion(w, d, {0.3, 0, 0, 0});
  CHECK(d.x == Approx(1.5 + 0.3 / std::sqrt(2.0)));
  CHECK(d.y == Approx(1.5 + 0.3 / std::sqrt(2.0)));
}

TEST_CASE("world: walls stop the body agent_half short, a diagonal move slides along the wall", "[world]") {
  const World w = room();
  Pose p{1.5, 2.5, 0, 0};
  // 0.3 per step: 1.8, 2.1, ..., 3.6, then 3.9 would put the body's edge into the wall at x = 4.
  for (int t = 0; t < 7; ++t) apply_motion(w, p, {0.3, 0, 0, 0});
  CHECK(p.x == Approx(3.6));
  apply_motion(w, p, {0.3, 0, 0, 0});
  CHECK(p.x == Approx(4 - w.agent_half - kEps).margin(1e-9));
  for (int t = 0; t < 5; ++t) apply_motion(w, p, {0.3, 0, 0, 0});
  CHECK(p.x == Approx(4 - w.agent_half - kEps).margin(1e-9));
  CHECK(p.y == Approx(2.5));
  // One long move is stopped at the first solid cell as well (left wall at x = 1).
  Pose l{3.5, 2.5, M_PI, 0};
  apply_motion(w, l, {5.0, 0, 0, 0});
  CHECK(l.x == Approx(1 + w.agent_half + kEps).margin(1e-9));
  // Against the right wall at 45 degrees: x is blocked, y keeps its full component.
  Pose s{3.7, 2.0, M_PI / 4, 0};
  apply_motion(w, s, {0.3, 0, 0, 0});
  CHECK(s.x == Approx(4 - w.agent_half - kEps).margin(1e-9));
  CHECK(s.y == Approx(2.0 + 0.3 / std::sqrt(2.0)));
  // Into the top-right corner: both axes stop.
  Pose c{3.7, 1.3, -M_PI / 4, 0};
  apply_motion(w, c, {0.3, 0, 0, 0});
  CHECK(c.x == Approx(4 - w.agent_half - kEps).margin(1e-9));
  CHECK(c.y == Approx(1 + w.agent_half + kEps).margin(1e-9));
}

TEST_CASE("world: a closed door is solid, an open door is not", "[world]") {
  World w;
  w.grid = TextGrid::parse("*******\n*  X  *\n*  D  *\n*******\n");
  CHECK_FALSE(w.passable(2, 1, 3, 1));
  CHECK(w.passable(2, 2, 3, 2));
  Pose shut{2.5, 1.5, 0, 0}, open{2.5, 2.5, 0, 0};
  for (int t = 0; t < 15; ++t) {
    apply_motion(w, shut, {0.3, 0, 0, 0});
    apply_motion(w, open, {0.3, 0, 0, 0});
  }
  CHECK(shut.x == Approx(3 - w.agent_half - kEps).margin(1e-9));
  CHECK(open.x == Approx(6 - w.agent_half - kEps).margin(1e-9));  // through the door to the far wall
}

TEST_CASE("world: heading wraps into [-pi, pi], pitch is clamped to +-40 degrees", "[world]") {
  const World w = room();
  Pose p{2.5, 2.5, 3.0, 0};
  apply_motion(w, p, {0, 0, 0.5, 0});
  CHECK(p.heading == Approx(3.5 - 2 * M_PI));
  apply_motion(w, p, {0, 0, -7 * M_PI, 0});
  CHECK(std::abs(p.heading) <= M_PI);
  CHECK(std::remainder(p.heading - (3.5 - 9 * M_PI), 2 * M_PI) == Approx(0).margin(1e-9));
  apply_motion(w, p, {0, 0, 0, 0.5});
  CHECK(p.pitch == Approx(0.5));
  apply_motion(w, p, {0, 0, 0, 0.5});
  CHECK(p.pitch == Approx(40 * M_PI / 180));
  apply_motion(w, p, {0, 0, 0, -3});
  CHECK(p.pitch == Approx(-40 * M_PI / 180));
  CHECK(p.x == Approx(2.5));  // looking never moves
}

TEST_CASE("world: the arena's round wall keeps the centre radius - agent_half from the middle", "[world]") {
  World w;
  w.kind = WorldKind::kArena;
  w.arena_cx = 5, w.arena_cy = 5, w.arena_radius = 3;
  w.platform_x = 6, w.platform_y = 4, w.platform_half = 0.5;
  Pose p{5, 5, 0, 0};
  apply_motion(w, p, {10, 0, 0, 0});
  CHECK(p.x == Approx(5 + 3 - w.agent_half));
  CHECK(p.y == Approx(5));
  // Pushed out diagonally: projected back onto the circle along the same ray.
  Pose d{5, 5, M_PI / 4, 0};
  apply_motion(w, d, {10, 0, 0, 0});
  CHECK(std::hypot(d.x - 5, d.y - 5) == Approx(2.8));
  CHECK(d.x - 5 == Approx(d.y - 5));
  // Inside the circle nothing stops it (the grid plays no part in the arena).
  Pose in{5, 5, 0, 0};
  apply_motion(w, in, {1, 0, 0, 0});
  CHECK(in.x == Approx(6));
  // The hidden platform: a square of half side 0.5 around (6, 4), edges included.
  CHECK(at_goal(w, {6, 4, 0, 0}));
  CHECK(at_goal(w, {6.5, 3.5, 0, 0}));
  CHECK_FALSE(at_goal(w, {6.51, 4, 0, 0}));
  CHECK_FALSE(at_goal(w, {6, 4.51, 0, 0}));
  CHECK_FALSE(at_goal(w, {5, 5, 0, 0}));
}

TEST_CASE("world: platforms only step down, the body never climbs back", "[world]") {
  World w;
  w.kind = WorldKind::kSky;
  w.grid = TextGrid::parse("P  G\n");
  w.height = {3, 2, 2, 1};
  w.goal_x = 3, w.goal_y = 0;
  CHECK(w.cell_height(0, 0) == 3);
  CHECK(w.cell_height(9, 0) == 0);  // outside
  CHECK(w.passable(0, 0, 1, 0));    // down
  CHECK_FALSE(w.passable(1, 0, 0, 0));  // up
  CHECK(w.passable(1, 0, 2, 0));    // level
  CHECK(w.passable(2, 0, 1, 0));
  CHECK(w.passable(1, 0, 1, 0));    // staying in one's own cell
  CHECK_FALSE(w.passable(0, 0, 0, 1));  // void
  // The same heights on a grid world do not matter.
  World flat = w;
  flat.kind = WorldKind::kGrid;
  CHECK(flat.passable(1, 0, 0, 0));

  Pose p{0.5, 0.5, 0, 0};
  apply_motion(w, p, {0.3, 0, 0, 0});
  CHECK(p.x == Approx(0.8));
  apply_motion(w, p, {0.3, 0, 0, 0});
  CHECK(p.x == Approx(1.1));  // stepped down onto cell 1
  // Turning round and walking back: the centre stays in cell 1 however long it walks.
  apply_motion(w, p, {0, 0, M_PI, 0});
  for (int t = 0; t < 10; ++t) {
    apply_motion(w, p, {0.3, 0, 0, 0});
    CHECK(std::floor(p.x) == 1);
  }
  CHECK(p.x == Approx(1 + kEps).margin(1e-9));
  // The one-row scene is walled above and below by the void.
  Pose up{1.5, 0.5, -M_PI / 2, 0};
  apply_motion(w, up, {0.35, 0, 0, 0});
  CHECK(up.y == Approx(w.agent_half + kEps).margin(1e-9));
}

TEST_CASE("world: the grid goal test is the goal cell, whatever the position inside it", "[world]") {
  const World w = room();
  CHECK(at_goal(w, {3.01, 1.99, 0, 0}));
  CHECK(at_goal(w, {3.5, 1.5, 1, 0}));
  CHECK_FALSE(at_goal(w, {2.99, 1.5, 0, 0}));
  CHECK_FALSE(at_goal(w, {3.5, 2.0, 0, 0}));
  World none = room();
  none.goal_x = none.goal_y = -1;
  CHECK_FALSE(at_goal(none, {3.5, 1.5, 0, 0}));
}
