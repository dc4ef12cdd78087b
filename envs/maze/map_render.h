// Top-down pictures of a maze world (layout, regions, doors, goal, hidden platform, heights, the
// agent) and helpers to turn observations into pictures; for docs, `cec env render` and debugging.
#pragma once
#include <cstdint>
#include <vector>

#include "envs/maze/world.h"

namespace cec::envs::maze {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // height x width x 3, row-major
};

Image render_map(const World& world, const Pose& pose, int cell_px = 16);
// A CHW uint8 RGB frame as an image, each pixel repeated scale x scale times.
Image chw_to_image(const uint8_t* chw, int height, int width, int scale = 1);
// A symbolic view (C x S x S) as a picture: solid cells dark, regions tinted, goal gold, cells the
// occluded view does not see blue-grey.
Image symbolic_to_image(const uint8_t* sym, int size, int scale = 8);
// Images side by side (top-aligned, black padding), with a `gap` of black pixels.
Image hstack(const std::vector<Image>& images, int gap = 4);

}  // namespace cec::envs::maze
