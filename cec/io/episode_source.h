// One dataset file read as a list of episodes, whatever its format: an episode store folder (the
// PPO recorder's) or a RoboMimic HDF5 file. The curricula and the loaders read through this
// interface only; each format owns its locking, so every const call is safe from several
// threads at once (an episode store's reader is safe for concurrent reads; RoboMimic reads are
// serialised by the source's own mutex). HDF5's library lock still runs one read at a time.
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cec/core/torch_dtype.h"

namespace cec::io {

enum class SourceFormat { EpisodeStore, RoboMimic };
// "episode store", "RoboMimic file".
const char* format_name(SourceFormat format);

// The metadata of one episode, as the file records it: what curricula select and order by.
struct SourceEpisode {
  int64_t index = 0;    // the address read() takes: store episode index, or RoboMimic demo position
  std::string name;     // how errors and Batch::sources name it ("episode 12", "demo_7")
  std::string task;     // store: the task; RoboMimic: ""
  double difficulty = 0.0;
  int64_t stage = 0;    // learning stage: PPO update index (-1 unknown); RoboMimic: the demo number
  int64_t frames = -1;  // learning stage in environment frames (-1 unknown); breaks ties of stage
  double ret = 0.0;     // store: episode return
  bool success = false; // RoboMimic: true (robomimic keeps successful demos only)
  int64_t length = 0;   // number of steps (= actions); a terminal observation is not a step
};

// The arrays of one episode as stored (dtypes and layouts of the file; images of a RoboMimic file
// [T,H,W,C]); the terminal / next observation is not part of obs.
struct EpisodeArrays {
  std::map<std::string, torch::Tensor> obs;       // key -> [T, ...]
  std::map<std::string, torch::Tensor> next_obs;  // RoboMimic next_obs/<key>, when asked for
  torch::Tensor actions;                          // [T] or [T, A]
  torch::Tensor rewards, dones;                   // [T], when asked for
};

struct EpisodeParts {
  bool rewards = false;   // rewards and dones
  bool next_obs = false;  // next_obs/<key> of the same keys (RoboMimic only: an InputError otherwise)
};

class EpisodeSource {
 public:
  virtual ~EpisodeSource() = default;
  virtual SourceFormat format() const = 0;
  virtual const std::string& path() const = 0;
  // Every episode, in the file's order (store order; RoboMimic demos by integer number).
  virtual const std::vector<SourceEpisode>& episodes() const = 0;
  // RoboMimic: the indices of the demos listed under mask/<key>, ascending. An InputError when
  // the file has no such key, the list is empty, or the format has no filter keys (a store).
  virtual std::vector<int64_t> filter(const std::string& key) const = 0;
  // Per-step types of the observation keys and of the actions of one episode.
  virtual std::map<std::string, core::ArraySpec> obs_specs(int64_t index) const = 0;
  virtual core::ArraySpec action_spec(int64_t index) const = 0;
  // The observation `keys` and the actions of one episode, and the parts asked for; InputErrors
  // name the file, the episode and the key.
  virtual EpisodeArrays read(int64_t index, const std::vector<std::string>& keys, EpisodeParts parts = {}) const = 0;
};

// Opens `path` as an episode store folder or a RoboMimic file (an InputError when it is neither).
std::unique_ptr<EpisodeSource> open_episode_source(const std::string& path);

}  // namespace cec::io
