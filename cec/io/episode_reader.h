// Reading an episode store: every episode's metadata at open, data lazily per key and step range,
// from several threads at once (through the thread-safe HDF5 build's own lock, checked at open).
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cec/io/episode.h"

namespace cec::io {

// Read access to a store: metadata of all episodes at open (cheap), data loaded lazily per key and
// step range. All const methods are safe to call from several threads at once: the reader takes no
// lock of its own and relies on HDF5's, so opening one fails (cec::Error) when the linked HDF5
// library is not built thread-safe.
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

}  // namespace cec::io
