// Rollout runner: success rate over episodes, early stop on success, the episode-start callback
// and the video file.
#include <catch2/catch.hpp>

#include "cec/core/error.h"

#include <filesystem>
#include <opencv2/videoio.hpp>

#include "envs/manip/demonstrator.h"
#include "envs/manip/rollout.h"
#include "test_paths.h"

using namespace cec::envs::manip;

TEST_CASE("manip rollouts: success rate over episodes, early stop, video", "[manip]") {
  ManipEnv env{ManipEnvOptions{}};
  const std::string video = std::string(CEC_BINARY_DIR) + "/test_manip_rollout.avi";
  std::filesystem::remove(video);
  RolloutOptions ro;
  ro.episodes = 2;
  ro.horizon = 15;
  ro.video_path = video;
  ro.video_size = 64;
  int starts = 0;
  // Lifting straight up with the gripper open never solves Lift: every episode runs the horizon.
  const RolloutResult r = run_rollouts(
      env, [](const ManipObs&) { return Action{0, 0, 1, 0, 0, 0, -1}; }, ro,
      [&](int) { ++starts; });
  CHECK(starts == 2);
  CHECK(r.episodes == 2);
  CHECK(r.successes == 0);
  CHECK(r.success_rate == 0.0);
  CHECK(r.lengths == std::vector<int>{15, 15});
  cv::VideoCapture cap(video);
  REQUIRE(cap.isOpened());
  CHECK(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)) == 2 * 16);
  ro.video_path = "rollout.gif";
  const ManipPolicy idle = [](const ManipObs&) { return Action{}; };
  CHECK_THROWS_AS(run_rollouts(env, idle, ro), cec::InputError);
}

TEST_CASE("manip rollouts: a policy that solves Lift stops early and scores 100%", "[manip]") {
  ManipEnv env{ManipEnvOptions{}};
  Demonstrator demo(operator_by_name("better_operator_1"), 3);
  bool fresh = true;
  const ManipPolicy policy = [&](const ManipObs&) {
    if (fresh) demo.reset(env), fresh = false;
    return demo.act(env);
  };
  RolloutOptions ro;
  ro.episodes = 3;
  const RolloutResult r = run_rollouts(env, policy, ro, [&](int) { fresh = true; });
  CHECK(r.successes == 3);
  CHECK(r.success_rate == 1.0);
  for (int len : r.lengths) CHECK(len < 100);  // stopped at success, far before the horizon
}
