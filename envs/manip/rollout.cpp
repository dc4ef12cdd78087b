// Rollout runner (see rollout.h). Video frames are rendered from the chosen camera at their own
// size, independent of the policy's observation images.
#include "envs/manip/rollout.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cec/core/error.h"

namespace cec::envs::manip {
namespace {

cv::VideoWriter open_video(const RolloutOptions& o) {
  const bool mp4 = o.video_path.size() >= 4 && o.video_path.substr(o.video_path.size() - 4) == ".mp4";
  const bool avi = o.video_path.size() >= 4 && o.video_path.substr(o.video_path.size() - 4) == ".avi";
  if (!mp4 && !avi)
    fail_input("RolloutOptions", "video_path", "a file name ending in .avi or .mp4",
               "'" + o.video_path + "'");
  const int fourcc = mp4 ? cv::VideoWriter::fourcc('m', 'p', '4', 'v')
                         : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  cv::VideoWriter w(o.video_path, fourcc, o.video_fps, cv::Size(o.video_size, o.video_size));
  if (!w.isOpened())
    fail_input("RolloutOptions", "video_path", "a writable video file", "'" + o.video_path + "'");
  return w;
}

}  // namespace

RolloutResult run_rollouts(ManipEnv& env, const ManipPolicy& policy, const RolloutOptions& options,
                           const std::function<void(int)>& on_episode_start) {
  if (options.episodes <= 0)
    fail_input("RolloutOptions", "episodes", "> 0", std::to_string(options.episodes));
  if (options.horizon <= 0)
    fail_input("RolloutOptions", "horizon", "> 0", std::to_string(options.horizon));
  cv::VideoWriter video;
  if (!options.video_path.empty()) video = open_video(options);
  const int n = options.video_size;
  auto write_frame = [&]() {
    if (!video.isOpened()) return;
    std::vector<uint8_t> rgb = env.render(options.video_camera, n, n);
    cv::Mat frame(n, n, CV_8UC3, rgb.data()), bgr;
    cv::cvtColor(frame, bgr, cv::COLOR_RGB2BGR);
    video.write(bgr);
  };
  RolloutResult result;
  for (int e = 0; e < options.episodes; ++e) {
    if (on_episode_start) on_episode_start(e);
    core::Rng rng(core::mix_seed(options.seed, static_cast<uint64_t>(e)));
    ManipObs obs = env.reset(rng);
    write_frame();
    bool ok = false;
    int t = 0;
    while (t < options.horizon) {
      ManipStep step = env.step(policy(obs));
      ++t;
      write_frame();
      obs = std::move(step.obs);
      if (step.success) {
        ok = true;
        break;
      }
    }
    result.lengths.push_back(t);
    result.success.push_back(ok);
    result.successes += ok ? 1 : 0;
  }
  result.episodes = options.episodes;
  result.success_rate = static_cast<double>(result.successes) / options.episodes;
  return result;
}

}  // namespace cec::envs::manip
