// Continuous dynamics of the maze worlds.
#include "envs/maze/world.h"

#include <algorithm>
#include <cmath>

namespace cec::envs::maze {

bool World::passable(int fx, int fy, int tx, int ty) const {
  if (!grid.open(tx, ty)) return false;
  if (kind == WorldKind::kSky && !(fx == tx && fy == ty)) return cell_height(tx, ty) <= cell_height(fx, fy);
  return true;
}

namespace {

constexpr double kEps = 1e-6;

// Moves the body along one axis by `delta`, checking only the cells its leading edge enters, so a
// body that already overlaps a higher platform behind it (it just stepped down) is never stuck.
void move_axis(const World& w, Pose& p, double delta, bool along_x) {
  if (delta == 0) return;
  const double r = w.agent_half;
  const int cx = static_cast<int>(std::floor(p.x)), cy = static_cast<int>(std::floor(p.y));
  double& coord = along_x ? p.x : p.y;
  const double other = along_x ? p.y : p.x;
  const double target = coord + delta;
  const double lead_old = coord + (delta > 0 ? r : -r);
  const double lead_new = target + (delta > 0 ? r : -r);
  const int o_lo = static_cast<int>(std::floor(other - r + kEps)), o_hi = static_cast<int>(std::floor(other + r - kEps));
  int c = static_cast<int>(std::floor(lead_old + (delta > 0 ? -kEps : kEps)));
  const int c_end = static_cast<int>(std::floor(lead_new));
  const int step = delta > 0 ? 1 : -1;
  // Walk cell by cell in the direction of motion (moves are shorter than a cell, but stay exact).
  while (c != c_end) {
    const int next = c + step;
    for (int o = o_lo; o <= o_hi; ++o) {
      const bool ok = along_x ? w.passable(cx, cy, next, o) : w.passable(cx, cy, o, next);
      if (!ok) {
        coord = (delta > 0 ? next - r - kEps : next + 1 + r + kEps);
        return;
      }
    }
    c = next;
  }
  // The centre itself may only cross into a cell the agent may enter from its own: a body that
  // overlaps a higher platform behind it must not walk its centre back onto it.
  const int centre_old = along_x ? cx : cy, centre_new = static_cast<int>(std::floor(target));
  if (centre_new != centre_old) {
    const bool ok = along_x ? w.passable(cx, cy, centre_new, cy) : w.passable(cx, cy, cx, centre_new);
    if (!ok) {
      coord = delta > 0 ? centre_new - kEps : centre_old + kEps;
      return;
    }
  }
  coord = target;
}

}  // namespace

void apply_motion(const World& w, Pose& p, const Motion& m) {
  p.heading = std::remainder(p.heading + m.turn, 2 * M_PI);
  p.pitch = std::clamp(p.pitch + m.look, -kMaxPitch, kMaxPitch);
  const double c = std::cos(p.heading), s = std::sin(p.heading);
  // Right of heading (c, s) with y down is (-s, c).
  const double dx = c * m.forward - s * m.strafe, dy = s * m.forward + c * m.strafe;
  if (w.kind == WorldKind::kArena) {
    p.x += dx, p.y += dy;
    const double ox = p.x - w.arena_cx, oy = p.y - w.arena_cy, d = std::hypot(ox, oy);
    const double lim = w.arena_radius - w.agent_half;
    if (d > lim) {
      p.x = w.arena_cx + ox * lim / d;
      p.y = w.arena_cy + oy * lim / d;
    }
    return;
  }
  move_axis(w, p, dx, true);
  move_axis(w, p, dy, false);
}

bool at_goal(const World& w, const Pose& p) {
  if (w.kind == WorldKind::kArena)
    return std::abs(p.x - w.platform_x) <= w.platform_half && std::abs(p.y - w.platform_y) <= w.platform_half;
  return static_cast<int>(std::floor(p.x)) == w.goal_x && static_cast<int>(std::floor(p.y)) == w.goal_y;
}

}  // namespace cec::envs::maze
