// Appending to an episode store: each episode committed whole by an atomic rename, then merged into
// segment files; a killed writer loses nothing it returned from append() for.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "cec/io/episode.h"

namespace cec::io {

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

}  // namespace cec::io
