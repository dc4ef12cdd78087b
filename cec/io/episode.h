// What the episode store holds: one episode's arrays and metadata, and the validation that turns an
// episode into the dtypes the store keeps (with errors naming the store and the key).
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <map>
#include <string>
#include <variant>

#include "cec/core/torch_dtype.h"

namespace cec::io {

// A free-form per-episode attribute.
using AttrValue = std::variant<int64_t, double, std::string>;

// Per-episode metadata: stored as attributes of the episode's group, read without touching data.
struct EpisodeInfo {
  int64_t index = -1;          // position in the store (set by the writer; ignored on append)
  std::string task;            // e.g. "goal_maze"
  double difficulty = 0.0;     // task difficulty level (e.g. maze size)
  int64_t stage_update = -1;   // learning stage: index of the source agent's update (-1 unknown)
  int64_t stage_frames = -1;   // learning stage: environment frames the agent had seen (-1 unknown)
  double episode_return = 0.0; // undiscounted return
  bool success = false;
  int64_t length = 0;          // number of steps T (set by the writer from the data)
  int64_t seed = -1;           // environment seed of the episode
  std::map<std::string, AttrValue> extra;  // free-form attributes (names must not clash above)

  // Filled by the reader: per-step types of every observation key and of the actions.
  std::map<std::string, core::ArraySpec> obs_specs;
  core::ArraySpec action_spec;
  bool has_terminal_obs = false;
};

// One episode of T steps. Step t pairs observation o_t with the action a_t taken at it, the reward
// r_t received after it and done_t (true at the last step of a finished episode).
struct Episode {
  EpisodeInfo info;
  std::map<std::string, torch::Tensor> obs;  // key -> [T, ...] any dtype (uint8 images, float32, int)
  torch::Tensor actions;                     // [T] int64 (discrete) or [T, A] float32 (continuous)
  torch::Tensor rewards;                     // [T] float32
  torch::Tensor dones;                       // [T] bool
  // Optional: the observation after the last action (key -> [1, ...]), same keys as obs.
  std::map<std::string, torch::Tensor> terminal_obs;
};

// True for the attribute names the store gives EpisodeInfo's own fields ("task", "return", ...),
// which `extra` must not use.
bool is_standard_attr(const std::string& name);

// The episode as the store keeps it (rewards float32, dones bool, actions int64 or float32, every
// array contiguous; info.index = index, info.length = T), or an InputError naming `where`,
// "episode <index>" and the key: shapes, dtypes, key names, finite values, T > 0.
Episode validated_episode(const std::string& where, int64_t index, const Episode& in);

// Fails (InputError "where: key: expected finite values, found NaN or inf at step S") when the
// floating tensor t [T, ...] holds a NaN or inf; S counts from step_offset.
void require_finite_steps(const std::string& where, const std::string& key, const torch::Tensor& t,
                          int64_t step_offset = 0);

}  // namespace cec::io
