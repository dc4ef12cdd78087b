// What the baselines (DT, AT on the mazes; BC-RNN, BCQ, CQL on RoboMimic files) train on: whole
// recorded trajectories held in memory, and the batch types their samplers build from them.
#pragma once
#include <torch/torch.h>

#include <map>
#include <string>
#include <vector>

namespace cec::baselines {

using ObsMap = std::map<std::string, torch::Tensor>;

// One recorded episode (maze PPO episode store) or demonstration (RoboMimic file), T steps.
// Step t pairs observation o_t with the action a_t taken at it and the reward r_t received for it.
struct Trajectory {
  ObsMap obs;              // key -> [T, ...]: images / symbolic views uint8 CHW, low-dim float32
  torch::Tensor actions;   // [T] int64 (discrete) or [T, A] float32 in [-1, 1] (continuous)
  torch::Tensor rewards;   // [T] float32
  torch::Tensor dones;     // [T] float32 0/1: RoboMimic's `dones` (done_mode 2: success state next,
                           // or the last step); episode stores: 1 at the last step only
  ObsMap next_obs;         // key -> [T, ...] o_{t+1} (RoboMimic `next_obs`); empty when not loaded
  std::string source;      // "<file> <episode name>", for messages
  int64_t level = 0;       // index of the curriculum level it was drawn from (0 when there is one)

  int64_t length() const { return actions.defined() ? actions.size(0) : 0; }
  double ret() const { return rewards.defined() ? rewards.sum().item<double>() : 0.0; }
};

// A batch of single transitions (s, a, r, s', done): BCQ and CQL (robomimic seq_length = n_step = 1).
struct TransitionBatch {
  ObsMap obs;              // key -> [B, ...]
  ObsMap next_obs;         // key -> [B, ...]
  torch::Tensor actions;   // [B, A] float32
  torch::Tensor rewards;   // [B] float32
  torch::Tensor dones;     // [B] float32 0/1
};

// A batch of fixed-length windows of consecutive steps: BC-RNN (robomimic seq_length 10).
struct WindowBatch {
  ObsMap obs;              // key -> [B, T, ...]
  torch::Tensor actions;   // [B, T, A] float32
};

}  // namespace cec::baselines
