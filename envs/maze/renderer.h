// Ego-centric observations: a ray-cast RGB frame (CHW uint8) and a cheap symbolic local grid.
//
// Camera model (what tests recompute independently): a pinhole with horizontal field of view
// `hfov`, focal length f = (W/2) / tan(hfov/2) pixels, square pixels, the horizon at row
// H/2 + f*tan(pitch) (pixel row y spans [y, y+1)). A wall face at perpendicular distance d covers the
// rows whose centre y+0.5 lies in [horizon - (wall_height - eye_height)*f/d, horizon + eye_height*f/d).
#pragma once
#include <cstdint>
#include <vector>

#include "envs/maze/world.h"

namespace cec::envs::maze {

inline constexpr Rgb kCeiling{150, 190, 230};
inline constexpr Rgb kFloorColour{96, 88, 80};
inline constexpr Rgb kGoalColour{255, 215, 0};
inline constexpr Rgb kClosedDoorColour{120, 60, 20};
inline constexpr Rgb kSky{170, 205, 240};
inline constexpr Rgb kVoid{20, 24, 48};
// Wall faces whose normal is along y are darker; texture texels are darker on their "dark" half.
inline constexpr double kYFaceShade = 0.85;
inline constexpr double kTexelShade = 0.8;
inline constexpr double kGoalHalfWidth = 0.25;  // goal object: a box 0.5 wide, 0.6 high
inline constexpr double kGoalHeight = 0.6;

Rgb shade(Rgb c, double f);

// Symbolic view channels, each S x S uint8, agent at the centre cell facing "up" (row 0):
inline constexpr int kSymbolicChannels = 4;
//   0 solid: 1 where the agent could not enter (wall, closed door, void, higher platform, arena wall)
//   1 region: 1 + region index of the cell (room/corridor letter, arena cue sector; platform height
//     level for irreversible path), 0 for plain walls
//   2 goal: 1 on the goal cell (never for watermaze, whose platform is hidden)
//   3 relative height: 128 + (cell level - agent's level), clamped to [0, 255] (irreversible path)

class Renderer {
 public:
  Renderer(int height, int width, double hfov = 1.5707963267948966);
  int height() const { return h_; }
  int width() const { return w_; }
  double focal() const { return f_; }
  // Writes 3 x H x W uint8 into out_chw.
  void render_rgb(const World& world, const Pose& pose, uint8_t* out_chw);
  // The cells the camera sees from `pose` (the occluded symbolic view): seen[y * grid.width + x]
  // = 1 when some column's ray of the RGB frame reaches cell (x, y). Grid worlds: the cells a
  // column's ray crosses up to and including the first wall cell it hits (the cell whose face the
  // column shows). Arena: the cells a ray crosses before it meets the round wall. Sky maze: the
  // cells that paint at least one pixel of some column (platforms hidden behind nearer, higher
  // ones are not seen). Cells outside the grid are never seen. The agent's own cell is seen.
  void visible_cells(const World& world, const Pose& pose, std::vector<uint8_t>& seen);

 private:
  void cast_walls(const World& world, const Pose& pose);
  void fill_rows(double horizon, uint8_t* out);
  void draw_goal(const World& world, const Pose& pose, double horizon, uint8_t* out);
  // seen != nullptr: also marks the cells that paint a pixel (visible_cells).
  void render_sky(const World& world, const Pose& pose, uint8_t* out, std::vector<uint8_t>* seen = nullptr);

  int h_, w_;
  double f_;
  // Per column scratch: wall span (rows), colours, texture.
  std::vector<double> depth_, top_, bottom_;
  std::vector<Rgb> light_, dark_;
  std::vector<uint8_t> pattern_;
  std::vector<double> u4_;  // texture coordinate along the face, in quarters of a cell
  std::vector<uint8_t> covered_;
  std::vector<uint8_t> sky_scratch_;  // visible_cells of the sky maze paints into it
};

// The symbolic view's "unseen" value of the solid plane (channel 0) in the occluded view: a cell
// the camera does not see has solid 2, region 0, goal 0, relative height 128.
inline constexpr uint8_t kUnseen = 2;

// Writes kSymbolicChannels x size x size uint8 into out (size odd). seen == nullptr: the
// see-through view (every cell of the window as it is); else the occluded view: only the cells
// with seen[y * grid.width + x] (Renderer::visible_cells) hold their values, the others kUnseen,
// and the goal plane is set only on a seen goal cell.
void render_symbolic(const World& world, const Pose& pose, int size, uint8_t* out,
                     const std::vector<uint8_t>* seen = nullptr);

}  // namespace cec::envs::maze
