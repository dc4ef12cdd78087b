// Rollouts of an imitation policy on Lift or Can: episodes up to the horizon with early stop on
// success, the success rate, and optionally a video of every episode.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "envs/manip/manip_env.h"

namespace cec::envs::manip {

// Maps an observation to a 7-D action. Policies with memory keep it in the callable.
using ManipPolicy = std::function<Action(const ManipObs&)>;

struct RolloutOptions {
  int episodes = 10;
  int horizon = 500;               // RoboMimic MH rollout horizon
  uint64_t seed = 0;               // episode e is reset from Rng(mix_seed(seed, e))
  std::string video_path;          // empty: no video; ".avi" (MJPG) or ".mp4" (mp4v)
  std::string video_camera = "agentview";
  int video_size = 256;            // square frames
  int video_fps = 20;              // real time at 20 Hz control
};

struct RolloutResult {
  int episodes = 0, successes = 0;
  double success_rate = 0;
  std::vector<int> lengths;        // control steps of each episode
  std::vector<bool> success;
};

// Runs options.episodes episodes; `on_episode_start(e)` (may be empty) is called before each, so a
// policy can reset or keep its memory as its method requires.
RolloutResult run_rollouts(ManipEnv& env, const ManipPolicy& policy, const RolloutOptions& options,
                           const std::function<void(int)>& on_episode_start = {});

}  // namespace cec::envs::manip
