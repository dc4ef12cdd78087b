// The two formats behind io::EpisodeSource.
#include "cec/io/episode_source.h"

#include <sys/stat.h>

#include <algorithm>
#include <mutex>

#include "cec/core/error.h"
#include "cec/io/episode_store.h"
#include "cec/io/robomimic.h"

namespace cec::io {

const char* format_name(SourceFormat format) {
  return format == SourceFormat::EpisodeStore ? "episode store" : "RoboMimic file";
}

namespace {

class StoreSource final : public EpisodeSource {
 public:
  explicit StoreSource(const std::string& path) : reader_(path) {
    for (const auto& info : reader_.episodes()) {
      SourceEpisode e;
      e.index = info.index;
      e.name = "episode " + std::to_string(info.index);
      e.task = info.task;
      e.difficulty = info.difficulty;
      e.stage = info.stage_update;
      e.frames = info.stage_frames;
      e.ret = info.episode_return;
      e.success = info.success;
      e.length = info.length;
      episodes_.push_back(std::move(e));
    }
  }
  SourceFormat format() const override { return SourceFormat::EpisodeStore; }
  const std::string& path() const override { return reader_.path(); }
  const std::vector<SourceEpisode>& episodes() const override { return episodes_; }
  std::vector<int64_t> filter(const std::string& key) const override {
    fail_input(path(), "filter key '" + key + "'", "a RoboMimic file (filter keys live under mask/)", "an episode store");
  }
  std::map<std::string, core::ArraySpec> obs_specs(int64_t index) const override { return reader_.info(index).obs_specs; }
  core::ArraySpec action_spec(int64_t index) const override { return reader_.info(index).action_spec; }
  EpisodeArrays read(int64_t index, const std::vector<std::string>& keys, EpisodeParts parts) const override {
    if (parts.next_obs)
      fail_input(path(), "next_obs", "a RoboMimic file (transitions (s, a, r, s') from next_obs/<key>)", "an episode store");
    EpisodeArrays a;
    for (const auto& key : keys) a.obs[key] = reader_.read_obs(index, key);
    a.actions = reader_.read_actions(index);
    if (parts.rewards) {
      a.rewards = reader_.read_rewards(index);
      a.dones = reader_.read_dones(index);
    }
    return a;
  }

 private:
  EpisodeReader reader_;  // safe for concurrent const use
  std::vector<SourceEpisode> episodes_;
};

class RoboMimicSource final : public EpisodeSource {
 public:
  explicit RoboMimicSource(const std::string& path) : reader_(path) {
    int64_t pos = 0;
    for (const auto& d : reader_.demos()) {
      SourceEpisode e;
      e.index = pos++;
      e.name = d.name;
      e.stage = d.number;
      e.success = true;
      e.length = d.num_samples;
      episodes_.push_back(std::move(e));
    }
  }
  SourceFormat format() const override { return SourceFormat::RoboMimic; }
  const std::string& path() const override { return reader_.path(); }
  const std::vector<SourceEpisode>& episodes() const override { return episodes_; }
  std::vector<int64_t> filter(const std::string& key) const override {
    std::vector<std::string> names;
    {
      const std::lock_guard<std::mutex> lock(mu_);
      names = reader_.filter(key);
    }
    if (names.empty()) fail_input(path(), "mask/" + key, "a non-empty list of demos", "an empty filter key");
    std::map<std::string, int64_t> pos;
    for (const auto& e : episodes_) pos[e.name] = e.index;
    std::vector<int64_t> out;
    for (const auto& n : names) {
      const auto it = pos.find(n);
      if (it == pos.end()) fail_input(path(), "mask/" + key, "names of demos under data/", "'" + n + "'");
      out.push_back(it->second);
    }
    std::sort(out.begin(), out.end());
    return out;
  }
  std::map<std::string, core::ArraySpec> obs_specs(int64_t) const override { return reader_.obs_specs(); }
  core::ArraySpec action_spec(int64_t) const override {
    core::ArraySpec s;
    s.dtype = core::DType::kFloat64;
    s.shape = {reader_.action_dim()};
    return s;
  }
  EpisodeArrays read(int64_t index, const std::vector<std::string>& keys, EpisodeParts parts) const override {
    check(index >= 0 && index < static_cast<int64_t>(episodes_.size()),
          path() + ": demo index " + std::to_string(index) + " outside the file's " + std::to_string(episodes_.size()));
    const std::string& name = episodes_[static_cast<size_t>(index)].name;
    RoboMimicReadOptions next;
    next.next_obs = true;
    EpisodeArrays a;
    const std::lock_guard<std::mutex> lock(mu_);
    for (const auto& key : keys) a.obs[key] = reader_.read_obs(name, key);
    if (parts.next_obs)
      for (const auto& key : keys) a.next_obs[key] = reader_.read_obs(name, key, 0, -1, next);
    a.actions = reader_.read_actions(name);
    if (parts.rewards) {
      a.rewards = reader_.read_rewards(name);
      a.dones = reader_.read_dones(name);
    }
    return a;
  }

 private:
  RoboMimicReader reader_;
  std::vector<SourceEpisode> episodes_;
  mutable std::mutex mu_;  // the reader's HDF5 handles are not for concurrent use
};

}  // namespace

std::unique_ptr<EpisodeSource> open_episode_source(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    fail_input(path, "", "an episode store folder or a RoboMimic HDF5 file", "no such file or folder");
  if (is_episode_store(path)) return std::make_unique<StoreSource>(path);
  if (is_robomimic_file(path)) return std::make_unique<RoboMimicSource>(path);
  fail_input(path, "", "an episode store folder or a RoboMimic HDF5 file", "neither layout");
}

}  // namespace cec::io
