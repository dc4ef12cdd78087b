// One episode's scene (constant while the episode runs) and the agent's pose, with the
// continuous dynamics: turning, moving with wall collisions, step-down-only platforms, goal test.
// Coordinates: cell (x, y) of the text grid covers [x, x+1) x [y, y+1); one cell = 100 DeepMind Lab
// units; y grows downwards and heading 0 faces +x, heading +pi/2 faces +y (turning right).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "envs/maze/text_grid.h"

namespace cec::envs::maze {

enum class WorldKind {
  kGrid,   // goal maze / obstructed goal maze: walls on the grid, goal object in a cell
  kArena,  // watermaze: round wall, hidden square platform
  kSky,    // irreversible path: platforms at heights over a void
};

struct Pose {
  double x = 0, y = 0;
  double heading = 0;  // radians
  double pitch = 0;    // radians, positive looks up
};

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

struct World {
  WorldKind kind = WorldKind::kGrid;
  TextGrid grid;
  std::vector<int> height;  // per cell, platform height level (kSky); empty otherwise
  double level_height = 0.12;  // world height of one platform level (kSky)
  int goal_x = -1, goal_y = -1;  // goal cell (kGrid, kSky)
  // kArena: centre, wall radius, and the hidden platform (centre, half side).
  double arena_cx = 0, arena_cy = 0, arena_radius = 0;
  double platform_x = 0, platform_y = 0, platform_half = 0;
  Pose spawn;
  double goal_reward = 10.0;
  double wall_height = 1.0;   // camera model, see renderer.h
  double eye_height = 0.5;
  double agent_half = 0.2;    // agent is a square of this half side for collisions
  std::array<Rgb, 64> palette{};  // colour of region letter index i (region_index)

  int cell_height(int x, int y) const {
    return height.empty() || !grid.inside(x, y) ? 0 : height[static_cast<size_t>(y) * grid.width + x];
  }
  // Can the agent's body enter cell `to` while its centre is in cell `from`? Walls, closed doors
  // and void are solid; on platforms, a higher platform is solid too (steps only go down).
  bool passable(int from_x, int from_y, int to_x, int to_y) const;
};

// Per-step motion command, in the agent's frame.
struct Motion {
  double forward = 0;  // cells
  double strafe = 0;   // cells, positive to the right
  double turn = 0;     // radians, positive to the right
  double look = 0;     // radians, positive up
};

// Turns, then moves axis by axis, stopping the body at solid cells (kGrid, kSky) or at the round
// wall (kArena), so the agent slides along walls.
void apply_motion(const World& world, Pose& pose, const Motion& m);
// The goal test of the task: the goal cell (kGrid, kSky) or the hidden platform (kArena).
bool at_goal(const World& world, const Pose& pose);

constexpr double kMaxPitch = 0.6981317007977318;  // 40 degrees

}  // namespace cec::envs::maze
