// Every setting of a PPO source-agent run (`cec collect ppo`), with the values the configs under
// scripts/configs/ppo_*.yaml start from. One struct so a run folder's config.yaml says it all.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "envs/maze/maze_env.h"
#include "models/impala_cnn.h"
#include "models/symbolic_encoder.h"

namespace cec::rl {

struct PpoOptions {
  // The task. env.difficulty is the level trained at when `levels` is empty (the RL oracle); the
  // observation mode selects the encoder: "rgb" -> IMPALA CNN, "symbolic" -> symbolic encoder.
  envs::maze::MazeEnvOptions env;
  // Curriculum RL: train at levels[0], then adapt level by level (each level starts from the
  // previous level's agent) for frames_per_level[i] frames each. Empty: one level (env.difficulty).
  std::vector<double> levels;
  std::vector<int64_t> frames_per_level;
  int64_t total_frames = 2000000;  // single-level runs; a frame is one agent step of one env

  int num_envs = 16;     // envs stepped together (batched inference)
  int env_threads = 1;   // worker threads stepping them
  int rollout = 128;     // steps per env per update
  int bptt = 32;         // chunk length the GRU is trained through (divides rollout)
  int epochs = 4;
  int minibatches = 4;   // per epoch, over the rollout's chunks
  double lr = 3e-4;      // Adam
  double adam_eps = 1e-5;
  double gamma = 0.99;
  double lambda = 0.95;
  double clip = 0.2;
  double value_clip = 0.2;  // <= 0 disables value clipping
  double value_coef = 0.5;
  double entropy_coef = 0.01;
  double max_grad_norm = 0.5;
  bool normalise_advantages = true;  // per minibatch
  // r -> 5*tanh(r/5) on the learner's side (Sample Factory's DMLab shaping); the recorded episodes
  // keep the task's raw reward. (env.reward_shaping would shape the recorded rewards too.)
  bool reward_shaping = true;

  int hidden = 256;  // GRU state
  models::ImpalaCnnOptions impala;
  models::SymbolicEncoderOptions symbolic;

  uint64_t seed = 0;
  bool record = true;             // write every finished episode to <run>/episodes
  int checkpoint_every = 10;      // updates between checkpoints (and at each level end)
  std::string device = "cpu";
  bool tensorboard = true;        // TensorBoard scalars of every update (ppo/*, step = frames) in <run>

  // A small agent for CPU-scale runs on the goal maze's symbolic view: 16 envs on one thread,
  // rollout 32, BPTT 16, GRU 64, symbolic encoder [16, 32] -> 64, lr 5e-4, gamma 0.97. It learns
  // one room within ~30k frames (tests/rl/test_ppo_learns.cpp); the quickstart uses it.
  static PpoOptions cpu_small();

  template <class V>
  void fields(V& v) {
    v("env", env);
    v("levels", levels);
    v("frames_per_level", frames_per_level);
    v("total_frames", total_frames);
    v("num_envs", num_envs);
    v("env_threads", env_threads);
    v("rollout", rollout);
    v("bptt", bptt);
    v("epochs", epochs);
    v("minibatches", minibatches);
    v("lr", lr);
    v("adam_eps", adam_eps);
    v("gamma", gamma);
    v("lambda", lambda);
    v("clip", clip);
    v("value_clip", value_clip);
    v("value_coef", value_coef);
    v("entropy_coef", entropy_coef);
    v("max_grad_norm", max_grad_norm);
    v("normalise_advantages", normalise_advantages);
    v("reward_shaping", reward_shaping);
    v("hidden", hidden);
    v("impala", impala);
    v("symbolic", symbolic);
    v("seed", seed);
    v("record", record);
    v("checkpoint_every", checkpoint_every);
    v("device", device);
    v("tensorboard", tensorboard);
  }
};

// The levels a run trains through: `levels`, or the single env.difficulty (the task's test level
// when negative); and the frames of each. Throws cec::InputError naming the key on bad settings
// (where = the config file).
struct LevelPlan {
  std::vector<double> difficulty;
  std::vector<int64_t> frames;
};
LevelPlan plan_levels(const PpoOptions& options, const std::string& where);
// Checks every numeric setting (ranges, divisibility); errors name the key and `where`.
void validate(const PpoOptions& options, const std::string& where);

}  // namespace cec::rl
