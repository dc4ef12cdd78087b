// Dataset files behind a curriculum: metadata as episode references.
#include "curricula/source_file.h"

#include <sys/stat.h>

#include <algorithm>

#include "cec/core/error.h"

namespace cec::curricula {

SourceFile::SourceFile(const std::string& path, int source) : path_(path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    fail_input(path, "", "an episode store folder or a RoboMimic HDF5 file", "no such file or folder");
  if (io::is_episode_store(path)) {
    store_ = std::make_unique<io::EpisodeReader>(path);
    for (const auto& info : store_->episodes()) {
      EpisodeRef e;
      e.source = source;
      e.index = info.index;
      e.name = "episode " + std::to_string(info.index);
      e.task = info.task;
      e.difficulty = info.difficulty;
      e.stage = info.stage_update;
      e.frames = info.stage_frames;
      e.ret = info.episode_return;
      e.success = info.success;
      e.length = info.length;
      refs_.push_back(std::move(e));
    }
  } else if (io::is_robomimic_file(path)) {
    robomimic_ = std::make_unique<io::RoboMimicReader>(path);
    int64_t pos = 0;
    for (const auto& d : robomimic_->demos()) {
      EpisodeRef e;
      e.source = source;
      e.index = pos++;
      e.name = d.name;
      e.stage = d.number;
      // Demonstrations are successful by construction (robomimic keeps only successful ones).
      e.success = true;
      e.length = d.num_samples;
      refs_.push_back(std::move(e));
    }
  } else {
    fail_input(path, "", "an episode store folder or a RoboMimic HDF5 file", "neither layout");
  }
}

std::vector<int64_t> SourceFile::filter(const std::string& key) const {
  if (!robomimic_)
    fail_input(path_, "filter key '" + key + "'", "a RoboMimic file (filter keys live under mask/)",
               "an episode store");
  std::vector<std::string> names;
  {
    std::lock_guard<std::mutex> lock(robomimic_mu_);
    names = robomimic_->filter(key);
  }
  if (names.empty()) fail_input(path_, "mask/" + key, "a non-empty list of demos", "an empty filter key");
  std::map<std::string, int64_t> pos;
  for (const auto& e : refs_) pos[e.name] = e.index;
  std::vector<int64_t> out;
  for (const auto& n : names) {
    auto it = pos.find(n);
    if (it == pos.end()) fail_input(path_, "mask/" + key, "names of demos under data/", "'" + n + "'");
    out.push_back(it->second);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::map<std::string, io::ArraySpec> SourceFile::obs_specs(const EpisodeRef& e) const {
  if (store_) return store_->info(e.index).obs_specs;
  return robomimic_->obs_specs();
}

io::ArraySpec SourceFile::action_spec(const EpisodeRef& e) const {
  if (store_) return store_->info(e.index).action_spec;
  io::ArraySpec s;
  s.dtype = torch::kFloat64;
  s.shape = {robomimic_->action_dim()};
  return s;
}

}  // namespace cec::curricula
