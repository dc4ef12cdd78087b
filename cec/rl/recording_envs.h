// N envs stepped together for PPO (through envs::VectorEnv: its thread pool, seed rule and
// auto-reset), each keeping its running episode whole: the finished episodes are handed over for
// recording, and the running ones can be rebuilt exactly after a kill by replaying their logged
// actions (so a resumed run plays the same episodes).
#pragma once
#include <torch/torch.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "envs/env.h"
#include "envs/vector_env.h"

namespace cec::rl {

// One episode played to its end: observation t is the one action t was taken at.
struct PlayedEpisode {
  int env = 0;              // which env of the batch played it
  int64_t env_episode = 0;  // k: the env's episode counter
  uint64_t seed = 0;        // EpisodeConfig seed (a function of the run seed, env and k)
  double difficulty = 0;
  std::vector<torch::Tensor> obs;  // T observations [C, H, W] of the policy's field
  std::vector<int64_t> actions;    // T
  std::vector<float> rewards;      // T raw task rewards (before any shaping)
  bool success = false;
  double episode_return = 0;       // sum of raw rewards
  int64_t length() const { return static_cast<int64_t>(actions.size()); }
};

// What a checkpoint needs to rebuild env i's running episode: its counter, level and actions.
struct RunningEpisodeState {
  int64_t env_episode = 0;
  double difficulty = 0;
  std::vector<int64_t> actions;
};

struct EnvBatchStep {
  torch::Tensor raw_reward_n;  // [N] float32, the task's reward of this step
  torch::Tensor done_n;        // [N] bool
  torch::Tensor success_n;     // [N] bool
  std::vector<PlayedEpisode> finished;  // episodes that ended in this step, by env index
};

class RecordingEnvs {
 public:
  using Factory = std::function<std::unique_ptr<envs::Env>(int index)>;
  // `field`: the observation field the policy reads (and that is recorded).
  RecordingEnvs(const Factory& make_env, int num_envs, int threads, uint64_t seed, std::string field);

  const envs::Spec& spec() const { return envs_.spec(); }
  int size() const { return envs_.size(); }
  const std::string& field() const { return field_; }
  // Level of every env's next episode (running episodes finish at their level).
  void set_difficulty(double difficulty);
  // Starts every env at episode 0 at the current difficulty.
  void start();
  // Abandons the running episodes (never recorded: they are incomplete) and starts every env on
  // its next episode at the current difficulty (a new curriculum level).
  void restart();
  // The batched observation [N, ...] (overwritten in place by step) and first flags [N].
  const torch::Tensor& obs() const { return obs_; }
  const torch::Tensor& first() const { return first_; }
  envs::VectorEnv& vector_env() { return envs_; }
  EnvBatchStep step(const torch::Tensor& actions_n);

  std::vector<RunningEpisodeState> running_state() const;
  // Rebuilds every env's running episode by resetting it with its seed and replaying its actions.
  void restore(const std::vector<RunningEpisodeState>& state);
  uint64_t episode_seed(int env, int64_t k) const;

 private:
  struct Slot {
    PlayedEpisode running;
    PlayedEpisode finished;  // set by the hook when the running one ended in this step
    bool ended = false;
  };
  // Appends the current observation row of every env to its running episode.
  void log_obs();

  envs::VectorEnv envs_;
  std::string field_;
  double difficulty_ = 0;
  std::vector<Slot> slots_;
  torch::Tensor obs_, first_;  // views of the vector env's batch (field rows, first flags)
};

}  // namespace cec::rl
