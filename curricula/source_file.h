// One dataset file a curriculum draws from, opened once: either an episode store (folder) or a
// RoboMimic HDF5 file. Gives every episode's metadata as EpisodeRefs and the filter-key lists.
#pragma once
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cec/io/array_spec.h"
#include "cec/io/episode_store.h"
#include "cec/io/robomimic.h"
#include "curricula/episode_ref.h"

namespace cec::curricula {

class SourceFile {
 public:
  // Opens `path` as an episode store or a RoboMimic file (InputError when it is neither).
  // `source` is the index written into the EpisodeRefs.
  SourceFile(const std::string& path, int source);

  const std::string& path() const { return path_; }
  bool is_robomimic() const { return robomimic_ != nullptr; }
  // Every episode (store order) or demo (integer demo order) with its metadata.
  const std::vector<EpisodeRef>& episodes() const { return refs_; }
  // RoboMimic only: positions (into episodes()) of the demos listed under mask/<key>; an
  // InputError when the file is not RoboMimic, or the key is missing or empty.
  std::vector<int64_t> filter(const std::string& key) const;
  // Per-step types of the observation keys of one episode, and of its actions.
  std::map<std::string, io::ArraySpec> obs_specs(const EpisodeRef& e) const;
  io::ArraySpec action_spec(const EpisodeRef& e) const;

  // The open readers (exactly one is non-null). EpisodeReader is safe for concurrent const use;
  // RoboMimic reads go through robomimic_mutex().
  const io::EpisodeReader* store() const { return store_.get(); }
  const io::RoboMimicReader* robomimic() const { return robomimic_.get(); }
  std::mutex& robomimic_mutex() const { return robomimic_mu_; }

 private:
  std::string path_;
  std::unique_ptr<io::EpisodeReader> store_;
  std::unique_ptr<io::RoboMimicReader> robomimic_;
  std::vector<EpisodeRef> refs_;
  mutable std::mutex robomimic_mu_;
};

}  // namespace cec::curricula
