// Video writer and per-suite frames (see video.h).
#include "envs/video.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cec/core/error.h"
#include "envs/manip/manip_task_env.h"
#include "envs/maze/map_render.h"
#include "envs/maze/maze_env.h"

namespace cec::envs {

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

maze::Image scaled_to_height(const maze::Image& im, int height) {
  if (im.height == height) return im;
  cv::Mat src(im.height, im.width, CV_8UC3, const_cast<uint8_t*>(im.rgb.data())), dst;
  const int w = std::max(1, im.width * height / im.height);
  cv::resize(src, dst, cv::Size(w, height), 0, 0, cv::INTER_NEAREST);
  maze::Image out;
  out.width = w, out.height = height;
  out.rgb.assign(dst.data, dst.data + static_cast<size_t>(w) * height * 3);
  return out;
}
}  // namespace

Frame render_frame(Env& env, int size) {
  check(size > 0, "render_frame: size must be positive");
  Frame f;
  if (auto* m = manip::find_manip_env(env)) {
    f.width = f.height = size;
    f.rgb = m->manip().render("agentview", size, size);
    return f;
  }
  const maze::MazeEnv* mz = maze::find_maze_env(env);
  check(mz != nullptr, "render_frame: no picture for env '" + env.spec().task + "'");
  std::vector<maze::Image> parts{scaled_to_height(maze::render_map(mz->world(), mz->pose()), size)};
  const int rgb = env.spec().field("rgb");
  if (rgb >= 0) {
    const auto& s = env.spec().observations[rgb].shape;
    parts.push_back(scaled_to_height(
        maze::chw_to_image(env.observation().data(rgb), static_cast<int>(s[1]), static_cast<int>(s[2])), size));
  }
  const maze::Image im = maze::hstack(parts);
  f.width = im.width, f.height = im.height, f.rgb = im.rgb;
  return f;
}

struct VideoWriter::Impl {
  cv::VideoWriter writer;
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  const bool mp4 = ends_with(path, ".mp4"), avi = ends_with(path, ".avi");
  if (!mp4 && !avi) fail_input("video", "path", "a file name ending in .mp4 or .avi", "'" + path + "'");
  if (width <= 0 || height <= 0 || fps <= 0)
    fail_input("video " + path, "size/fps", "positive numbers",
               std::to_string(width) + "x" + std::to_string(height) + " at " + std::to_string(fps));
  const int fourcc = mp4 ? cv::VideoWriter::fourcc('m', 'p', '4', 'v') : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  impl_->writer.open(path, fourcc, fps, cv::Size(width, height));
  if (!impl_->writer.isOpened()) fail_input("video", "path", "a writable video file", "'" + path + "'");
}

VideoWriter::~VideoWriter() { close(); }

void VideoWriter::close() {
  if (impl_ && impl_->writer.isOpened()) impl_->writer.release();
}

void VideoWriter::write(const Frame& frame) {
  check(impl_->writer.isOpened(), "VideoWriter::write: the video is closed");
  check(frame.width > 0 && frame.height > 0 &&
            frame.rgb.size() == static_cast<size_t>(frame.width) * frame.height * 3,
        "VideoWriter::write: the frame's pixels do not match its size");
  cv::Mat rgb(frame.height, frame.width, CV_8UC3, const_cast<uint8_t*>(frame.rgb.data())), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::Mat canvas = cv::Mat::zeros(height_, width_, CV_8UC3);
  const double scale = std::min(static_cast<double>(width_) / frame.width, static_cast<double>(height_) / frame.height);
  const int w = std::max(1, static_cast<int>(frame.width * scale)), h = std::max(1, static_cast<int>(frame.height * scale));
  cv::Mat fitted;
  cv::resize(bgr, fitted, cv::Size(w, h), 0, 0, scale >= 1 ? cv::INTER_NEAREST : cv::INTER_AREA);
  fitted.copyTo(canvas(cv::Rect((width_ - w) / 2, (height_ - h) / 2, w, h)));
  impl_->writer.write(canvas);
  ++frames_;
}

}  // namespace cec::envs
