// One dataset file a curriculum draws from, opened once as an io::EpisodeSource (an episode store
// folder or a RoboMimic HDF5 file): every episode's metadata as EpisodeRefs, the filter-key lists,
// and the source itself for reading (safe from several threads; the source owns its locking).
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cec/core/torch_dtype.h"
#include "cec/io/episode_source.h"
#include "curricula/episode_ref.h"

namespace cec::curricula {

class SourceFile {
 public:
  // Opens `path` (InputError when it is neither format). `source` is the index written into the
  // EpisodeRefs.
  SourceFile(const std::string& path, int source);

  const std::string& path() const { return source_->path(); }
  bool is_robomimic() const { return source_->format() == io::SourceFormat::RoboMimic; }
  // Every episode (store order) or demo (integer demo order) with its metadata; ref.index is the
  // address the source's read() takes.
  const std::vector<EpisodeRef>& episodes() const { return refs_; }
  // RoboMimic only: positions (into episodes()) of the demos listed under mask/<key>; an
  // InputError when the file is not RoboMimic, or the key is missing or empty.
  std::vector<int64_t> filter(const std::string& key) const { return source_->filter(key); }
  // Per-step types of the observation keys of one episode, and of its actions.
  std::map<std::string, core::ArraySpec> obs_specs(const EpisodeRef& e) const { return source_->obs_specs(e.index); }
  core::ArraySpec action_spec(const EpisodeRef& e) const { return source_->action_spec(e.index); }
  const io::EpisodeSource& source() const { return *source_; }

 private:
  std::unique_ptr<io::EpisodeSource> source_;
  std::vector<EpisodeRef> refs_;
};

}  // namespace cec::curricula
