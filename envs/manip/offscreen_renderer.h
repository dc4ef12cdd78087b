// Off-screen RGB rendering of a MuJoCo scene through OSMesa (software OpenGL, no display needed):
// images come back upright (top row first), H x W x 3 uint8.
#pragma once
#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cec::envs::manip {

class OffscreenRenderer {
 public:
  // Images up to the model's off-screen buffer size (MJCF visual/global offwidth, offheight).
  explicit OffscreenRenderer(const mjModel* m);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Renders camera `camera` (a name in the model) into out[height * width * 3], upright.
  void render(const mjModel* m, mjData* d, const std::string& camera, int width, int height,
              uint8_t* out);
  std::vector<uint8_t> render(const mjModel* m, mjData* d, const std::string& camera, int width,
                              int height);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace cec::envs::manip
