// A thread-safe least-recently-used cache of loaded episodes, bounded in bytes. It only saves
// reads: what a batch contains never depends on what the cache holds.
#pragma once
#include <cstdint>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <utility>

#include "cec/data/episode_steps.h"

namespace cec::data {

class EpisodeCache {
 public:
  using Key = std::pair<int, int64_t>;  // (source file, episode index)
  using Loader = std::function<EpisodeSteps()>;

  // capacity_bytes <= 0 disables caching.
  explicit EpisodeCache(int64_t capacity_bytes) : capacity_(capacity_bytes) {}

  // The cached episode, or load() outside the lock, then cached when it fits (evicting the least
  // recently used). An episode larger than the capacity is returned without being cached.
  std::shared_ptr<const EpisodeSteps> get(const Key& key, const Loader& load);

  int64_t capacity() const { return capacity_; }
  int64_t bytes() const;       // bytes held now (always <= capacity)
  int64_t peak_bytes() const;  // most bytes ever held
  int64_t entries() const;
  int64_t hits() const;
  int64_t misses() const;
  void clear();

 private:
  struct Entry {
    std::shared_ptr<const EpisodeSteps> steps;
    int64_t bytes = 0;
    std::list<Key>::iterator lru;
  };
  const int64_t capacity_;
  mutable std::mutex mu_;
  std::list<Key> lru_;  // front = most recently used
  std::map<Key, Entry> map_;
  int64_t bytes_ = 0, peak_ = 0, hits_ = 0, misses_ = 0;
};

}  // namespace cec::data
