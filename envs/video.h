// Rollout videos of any env (`cec eval --video`): an MP4 (mp4v) or AVI (MJPG) writer through
// OpenCV with a fixed frame size, and the picture of an env's current state for each suite.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "envs/env.h"

namespace cec::envs {

struct Frame {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // height x width x 3, row-major
};

// The picture of env's current state, at most `size` pixels high: maze tasks show the top-down
// map (layout, goal, agent) beside the agent's first-person view when it has one; Lift and Can the
// agentview camera rendered at size x size.
Frame render_frame(Env& env, int size);

class VideoWriter {
 public:
  // `path` must end in .mp4 (mp4v) or .avi (MJPG): an input error naming the path otherwise, or
  // when the file cannot be opened. Frames are width x height; other sizes are scaled to fit and
  // centred on black.
  VideoWriter(const std::string& path, int width, int height, double fps);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  void write(const Frame& frame);
  int frames() const { return frames_; }
  // Flushes and closes the file (the destructor does too).
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_, frames_ = 0;
};

}  // namespace cec::envs
