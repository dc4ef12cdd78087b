// OSMesa + MuJoCo off-screen rendering (see offscreen_renderer.h). Each renderer owns its GL
// context and makes it current before drawing, so several environments can share a thread.
#include "envs/manip/offscreen_renderer.h"

#include <GL/osmesa.h>

#include <cstring>

#include "cec/core/error.h"

namespace cec::envs::manip {

struct OffscreenRenderer::Impl {
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> window;  // OSMesa's default framebuffer; drawing goes to MuJoCo's FBO
  int window_size = 0;
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext context;
  std::vector<uint8_t> flipped;

  void make_current() {
    check(OSMesaMakeCurrent(gl, window.data(), GL_UNSIGNED_BYTE, window_size, window_size),
          "OffscreenRenderer: OSMesaMakeCurrent failed");
  }
};

OffscreenRenderer::OffscreenRenderer(const mjModel* m) : impl_(std::make_unique<Impl>()) {
  const int attrs[] = {OSMESA_FORMAT,       OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                       OSMESA_STENCIL_BITS, 8,           OSMESA_PROFILE,    OSMESA_COMPAT_PROFILE,
                       0};
  impl_->gl = OSMesaCreateContextAttribs(attrs, nullptr);
  check(impl_->gl != nullptr, "OffscreenRenderer: could not create an OSMesa context");
  impl_->window_size = 64;
  impl_->window.assign(static_cast<size_t>(impl_->window_size) * impl_->window_size * 4, 0);
  impl_->make_current();
  mjv_defaultScene(&impl_->scene);
  mjv_defaultOption(&impl_->option);
  mjv_defaultCamera(&impl_->camera);
  mjr_defaultContext(&impl_->context);
  mjv_makeScene(m, &impl_->scene, 2000);
  // Shadows and reflections cost most of a software-rendered frame and carry no task information.
  impl_->scene.flags[mjRND_SHADOW] = 0;
  impl_->scene.flags[mjRND_REFLECTION] = 0;
  mjr_makeContext(m, &impl_->context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->context);
  check(impl_->context.currentBuffer == mjFB_OFFSCREEN,
        "OffscreenRenderer: MuJoCo's off-screen framebuffer is not available");
}

OffscreenRenderer::~OffscreenRenderer() {
  impl_->make_current();
  mjr_freeContext(&impl_->context);
  mjv_freeScene(&impl_->scene);
  OSMesaDestroyContext(impl_->gl);
}

void OffscreenRenderer::render(const mjModel* m, mjData* d, const std::string& camera, int width,
                               int height, uint8_t* out) {
  const int cam = mj_name2id(m, mjOBJ_CAMERA, camera.c_str());
  check(cam >= 0, "OffscreenRenderer: no camera named '" + camera + "' in the model");
  check(width > 0 && height > 0 && width <= impl_->context.offWidth &&
            height <= impl_->context.offHeight,
        "OffscreenRenderer: image " + std::to_string(width) + "x" + std::to_string(height) +
            " exceeds the off-screen buffer " + std::to_string(impl_->context.offWidth) + "x" +
            std::to_string(impl_->context.offHeight));
  impl_->make_current();
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->context);
  impl_->camera.type = mjCAMERA_FIXED;
  impl_->camera.fixedcamid = cam;
  mjv_updateScene(m, d, &impl_->option, nullptr, &impl_->camera, mjCAT_ALL, &impl_->scene);
  const mjrRect viewport = {0, 0, width, height};
  mjr_render(viewport, &impl_->scene, &impl_->context);
  const size_t row = static_cast<size_t>(width) * 3;
  impl_->flipped.resize(row * height);
  mjr_readPixels(impl_->flipped.data(), nullptr, viewport, &impl_->context);
  // OpenGL returns the bottom row first; RoboMimic stores images upright.
  for (int y = 0; y < height; ++y)
    std::memcpy(out + row * y, impl_->flipped.data() + row * (height - 1 - y), row);
}

std::vector<uint8_t> OffscreenRenderer::render(const mjModel* m, mjData* d,
                                               const std::string& camera, int width, int height) {
  std::vector<uint8_t> out(static_cast<size_t>(width) * height * 3);
  render(m, d, camera, width, height, out.data());
  return out;
}

}  // namespace cec::envs::manip
