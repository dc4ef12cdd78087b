// The episode store: the project's own crash-safe HDF5 format for recorded episodes (observations
// of any shape and dtype, actions, rewards, dones, per-episode metadata). Layout in docs/formats.md.
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "cec/io/array_spec.h"

namespace cec::io {

// Version written as the root attribute `cec_format_version` of every file of a store.
inline constexpr int64_t kEpisodeStoreVersion = 1;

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
  std::map<std::string, ArraySpec> obs_specs;
  ArraySpec action_spec;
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

// Collects an episode step by step (for recorders), then hands it over whole.
class EpisodeBuffer {
 public:
  // obs_t: key -> per-step tensor [...]; action: scalar int64 or [A] float32.
  void add_step(const std::map<std::string, torch::Tensor>& obs_t, const torch::Tensor& action,
                double reward, bool done);
  int64_t size() const { return static_cast<int64_t>(rewards_.size()); }
  // Stacks the steps into an Episode with `info` (length set) and clears the buffer.
  Episode take(EpisodeInfo info, std::map<std::string, torch::Tensor> terminal_obs = {});
  void clear();

 private:
  std::map<std::string, std::vector<torch::Tensor>> obs_;
  std::vector<torch::Tensor> actions_;
  std::vector<float> rewards_;
  std::vector<bool> dones_;
};

struct EpisodeWriterOptions {
  int64_t segment_episodes = 64;  // committed single-episode files are merged per this many
  int deflate_level = 4;          // 0..9, applied with the shuffle filter to every dataset
  int64_t chunk_bytes = 1 << 20;  // target chunk size; chunks span whole steps along time
  bool fsync = true;              // fsync each committed file (durability against power loss)
};

// Appends episodes to a store (a folder). Each append() writes the episode whole into its own
// file, fsyncs it and commits it by an atomic rename; every `segment_episodes` committed episodes
// are merged into one segment file, again committed by rename. A kill at any moment leaves every
// completed append() readable; constructing a writer on an existing store continues after its
// last committed episode (leftovers of a killed writer are removed). One writer per store.
class EpisodeWriter {
 public:
  explicit EpisodeWriter(const std::string& path, EpisodeWriterOptions options = {});
  ~EpisodeWriter();  // close(); errors are logged, not thrown
  EpisodeWriter(const EpisodeWriter&) = delete;
  EpisodeWriter& operator=(const EpisodeWriter&) = delete;

  // Validates (shapes, dtypes, finite values, T > 0), writes and commits; returns the index.
  int64_t append(const Episode& episode);
  int64_t size() const { return next_index_; }  // committed episodes in the store
  const std::string& path() const { return path_; }
  // Merges the remaining single-episode files into a segment. Appending after close() is allowed.
  void close();

 private:
  void compact();
  std::string path_;
  EpisodeWriterOptions options_;
  int64_t next_index_ = 0;
  std::vector<int64_t> loose_;  // committed episodes still in single-episode files
  int lock_fd_ = -1;            // flock held on <store>/writer.lock while this writer lives
};

// Read access to a store: metadata of all episodes at open (cheap), data loaded lazily per key and
// step range. All const methods are safe to call from several threads at once.
class EpisodeReader {
 public:
  explicit EpisodeReader(const std::string& path);
  ~EpisodeReader();
  EpisodeReader(const EpisodeReader&) = delete;
  EpisodeReader& operator=(const EpisodeReader&) = delete;

  const std::string& path() const { return path_; }
  int64_t size() const { return static_cast<int64_t>(infos_.size()); }
  const std::vector<EpisodeInfo>& episodes() const { return infos_; }
  const EpisodeInfo& info(int64_t episode) const;

  // Steps [begin, end) of one observation key (end = -1: to the end) in its stored dtype.
  torch::Tensor read_obs(int64_t episode, const std::string& key, int64_t begin = 0,
                         int64_t end = -1) const;
  torch::Tensor read_actions(int64_t episode, int64_t begin = 0, int64_t end = -1) const;
  torch::Tensor read_rewards(int64_t episode, int64_t begin = 0, int64_t end = -1) const;
  torch::Tensor read_dones(int64_t episode, int64_t begin = 0, int64_t end = -1) const;
  // The whole episode with the given observation keys (all keys when empty).
  Episode read(int64_t episode, const std::vector<std::string>& keys = {}) const;
  // Where episode i lives, for error messages: "<file>:/episodes/00000012".
  std::string locate(int64_t episode) const;

  struct Impl;

 private:
  std::string path_;
  std::vector<EpisodeInfo> infos_;
  std::unique_ptr<Impl> impl_;
};

// True when `path` is an episode store folder (holds the store marker file).
bool is_episode_store(const std::string& path);

}  // namespace cec::io
