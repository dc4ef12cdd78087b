// Top-down map and observation pictures, drawn with OpenCV.
#include "envs/maze/map_render.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "envs/maze/irreversible_path.h"
#include "envs/maze/maze_generator.h"
#include "envs/maze/renderer.h"
#include "envs/maze/tasks.h"

namespace cec::envs::maze {

namespace {

cv::Scalar bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }
Rgb mix(Rgb a, Rgb b, double t) {
  return {static_cast<uint8_t>(a.r * (1 - t) + b.r * t), static_cast<uint8_t>(a.g * (1 - t) + b.g * t),
          static_cast<uint8_t>(a.b * (1 - t) + b.b * t)};
}

Image from_mat(const cv::Mat& bgr_mat) {
  cv::Mat rgb;
  cv::cvtColor(bgr_mat, rgb, cv::COLOR_BGR2RGB);
  Image im{rgb.cols, rgb.rows, std::vector<uint8_t>(rgb.data, rgb.data + rgb.total() * 3)};
  return im;
}

}  // namespace

Image render_map(const World& w, const Pose& p, int px) {
  const TextGrid& g = w.grid;
  cv::Mat m(g.height * px, g.width * px, CV_8UC3, bgr({40, 40, 40}));
  const Rgb white{255, 255, 255};
  auto cell_rect = [&](int x, int y) { return cv::Rect(x * px, y * px, px, px); };
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const char e = g.at(x, y);
      Rgb c{40, 40, 40};
      if (w.kind == WorldKind::kSky) {
        c = g.open(x, y) ? w.palette[w.cell_height(x, y) % 16] : kVoid;
      } else if (e == kClosedDoor) {
        c = kClosedDoorColour;
      } else if (g.open(x, y)) {
        const int r = region_index(g.var(x, y));
        c = mix(r >= 0 ? w.palette[r % 64] : Rgb{128, 128, 128}, white, e == kDoor ? 0.2 : 0.55);
      } else if (w.kind == WorldKind::kArena) {
        c = kFloorColour;
      }
      cv::rectangle(m, cell_rect(x, y), bgr(c), cv::FILLED);
      if (w.kind == WorldKind::kSky && g.open(x, y) && px >= 12) {
        const std::string digit(1, height_digit(w.cell_height(x, y)));
        cv::putText(m, digit, cv::Point(x * px + px / 4, y * px + 3 * px / 4), cv::FONT_HERSHEY_PLAIN, px / 16.0,
                    cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      }
      if (e == kSpawn) cv::circle(m, cv::Point(x * px + px / 2, y * px + px / 2), std::max(1, px / 6), bgr({0, 160, 0}), cv::FILLED);
    }
  if (w.kind == WorldKind::kArena) {
    const cv::Point c(static_cast<int>(w.arena_cx * px), static_cast<int>(w.arena_cy * px));
    const int r = static_cast<int>(w.arena_radius * px);
    cv::circle(m, c, r, bgr(kFloorColour), cv::FILLED, cv::LINE_AA);
    for (int s = 0; s < 8; ++s)  // cue sectors; angle measured like the renderer's (atan2 + pi)
      cv::ellipse(m, c, cv::Size(r, r), 0, s * 45.0 + 180.0, (s + 1) * 45.0 + 180.0, bgr(w.palette[s]), std::max(2, px / 3),
                  cv::LINE_AA);
    const cv::Point a(static_cast<int>((w.platform_x - w.platform_half) * px), static_cast<int>((w.platform_y - w.platform_half) * px));
    const cv::Point b(static_cast<int>((w.platform_x + w.platform_half) * px), static_cast<int>((w.platform_y + w.platform_half) * px));
    cv::rectangle(m, a, b, bgr({90, 150, 255}), 2, cv::LINE_AA);
  }
  if (w.goal_x >= 0) {
    const cv::Rect r = cell_rect(w.goal_x, w.goal_y);
    cv::rectangle(m, cv::Rect(r.x + px / 6, r.y + px / 6, px - px / 3, px - px / 3), bgr(kGoalColour), cv::FILLED);
  }
  const cv::Point ap(static_cast<int>(p.x * px), static_cast<int>(p.y * px));
  const cv::Point ah(static_cast<int>((p.x + 0.7 * std::cos(p.heading)) * px), static_cast<int>((p.y + 0.7 * std::sin(p.heading)) * px));
  cv::circle(m, ap, std::max(2, static_cast<int>(w.agent_half * px)), cv::Scalar(0, 0, 255), cv::FILLED, cv::LINE_AA);
  cv::line(m, ap, ah, cv::Scalar(0, 0, 255), std::max(1, px / 8), cv::LINE_AA);
  return from_mat(m);
}

Image chw_to_image(const uint8_t* chw, int h, int w, int scale) {
  Image im{w * scale, h * scale, std::vector<uint8_t>(static_cast<size_t>(w) * h * scale * scale * 3)};
  const size_t plane = static_cast<size_t>(h) * w;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      for (int c = 0; c < 3; ++c)
        im.rgb[(static_cast<size_t>(y) * im.width + x) * 3 + c] = chw[c * plane + (y / scale) * w + x / scale];
  return im;
}

Image symbolic_to_image(const uint8_t* sym, int size, int scale) {
  Image im{size * scale, size * scale, std::vector<uint8_t>(static_cast<size_t>(size) * size * scale * scale * 3)};
  const auto palette = base_palette();
  const size_t plane = static_cast<size_t>(size) * size;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const size_t k = static_cast<size_t>(y / scale) * size + x / scale;
      // Unseen cells of the occluded view: a dark blue-grey, unlike wall (near black) or floor.
      Rgb c = sym[k] == kUnseen ? Rgb{70, 80, 110} : sym[k] ? Rgb{30, 30, 30} : Rgb{200, 200, 200};
      if (sym[plane + k]) c = mix(c, palette[(sym[plane + k] - 1) % 64], 0.6);
      if (sym[2 * plane + k]) c = kGoalColour;
      if (y / scale == size / 2 && x / scale == size / 2) c = Rgb{255, 0, 0};
      uint8_t* px = &im.rgb[(static_cast<size_t>(y) * im.width + x) * 3];
      px[0] = c.r, px[1] = c.g, px[2] = c.b;
    }
  return im;
}

Image hstack(const std::vector<Image>& images, int gap) {
  Image out;
  for (const auto& im : images) {
    out.width += im.width + (out.width > 0 ? gap : 0);
    out.height = std::max(out.height, im.height);
  }
  out.rgb.assign(static_cast<size_t>(out.width) * out.height * 3, 0);
  int x0 = 0;
  for (const auto& im : images) {
    for (int y = 0; y < im.height; ++y)
      std::copy(im.rgb.begin() + static_cast<size_t>(y) * im.width * 3, im.rgb.begin() + static_cast<size_t>(y + 1) * im.width * 3,
                out.rgb.begin() + (static_cast<size_t>(y) * out.width + x0) * 3);
    x0 += im.width + gap;
  }
  return out;
}

}  // namespace cec::envs::maze
