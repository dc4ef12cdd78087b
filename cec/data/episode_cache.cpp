// The byte-bounded LRU cache of loaded episodes.
#include "cec/data/episode_cache.h"

namespace cec::data {

std::shared_ptr<const EpisodeSteps> EpisodeCache::get(const Key& key, const Loader& load) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = map_.find(key);
    if (it != map_.end()) {
      ++hits_;
      lru_.splice(lru_.begin(), lru_, it->second.lru);
      return it->second.steps;
    }
    ++misses_;
  }
  auto steps = std::make_shared<const EpisodeSteps>(load());
  const int64_t b = steps->bytes();
  std::lock_guard<std::mutex> lock(mu_);
  auto it = map_.find(key);
  if (it != map_.end()) return it->second.steps;  // another thread loaded it meanwhile
  if (b > capacity_) return steps;
  while (bytes_ + b > capacity_) {
    const Key victim = lru_.back();
    lru_.pop_back();
    bytes_ -= map_.at(victim).bytes;
    map_.erase(victim);
  }
  lru_.push_front(key);
  map_.emplace(key, Entry{steps, b, lru_.begin()});
  bytes_ += b;
  peak_ = std::max(peak_, bytes_);
  return steps;
}

int64_t EpisodeCache::bytes() const {
  std::lock_guard<std::mutex> lock(mu_);
  return bytes_;
}
int64_t EpisodeCache::peak_bytes() const {
  std::lock_guard<std::mutex> lock(mu_);
  return peak_;
}
int64_t EpisodeCache::entries() const {
  std::lock_guard<std::mutex> lock(mu_);
  return static_cast<int64_t>(map_.size());
}
int64_t EpisodeCache::hits() const {
  std::lock_guard<std::mutex> lock(mu_);
  return hits_;
}
int64_t EpisodeCache::misses() const {
  std::lock_guard<std::mutex> lock(mu_);
  return misses_;
}
void EpisodeCache::clear() {
  std::lock_guard<std::mutex> lock(mu_);
  map_.clear();
  lru_.clear();
  bytes_ = 0;
}

}  // namespace cec::data
