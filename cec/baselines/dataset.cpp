// Loading the baselines' training trajectories.
#include "cec/baselines/dataset.h"

#include <algorithm>
#include <cstdio>
#include <mutex>

#include "cec/core/error.h"

namespace cec::baselines {

namespace {

// One episode's (s, a, r, done[, s']) as the loader preprocesses observations and actions.
Trajectory load_trajectory(const curricula::SourceFile& file, const curricula::EpisodeRef& ref,
                           const data::ObsPreprocessing& prep, bool next_obs) {
  io::EpisodeParts parts;
  parts.rewards = true;
  parts.next_obs = next_obs;
  io::EpisodeArrays stored = data::read_episode(file, ref, prep.keys, parts);
  const std::string where = file.path() + " " + ref.name;
  data::EpisodeSteps steps = data::preprocess_steps(file, ref, prep, stored);
  Trajectory t;
  t.obs = std::move(steps.obs);
  t.actions = std::move(steps.actions);
  if (next_obs)
    for (const auto& key : prep.keys)
      t.next_obs[key] = data::preprocess_obs(std::move(stored.next_obs.at(key)), file, prep, key,
                                             ref.name + " next_obs/" + key, ref.length);
  t.rewards = stored.rewards.to(torch::kFloat32);
  if (t.rewards.dim() != 1 || t.rewards.size(0) != ref.length)
    fail_input(where, "rewards", "[" + std::to_string(ref.length) + "] (one per action)",
               "[" + std::to_string(t.rewards.numel()) + "]");
  if (!torch::isfinite(t.rewards).all().item<bool>()) fail_input(where, "rewards", "finite values", "NaN or inf");
  if (file.is_robomimic()) {
    const torch::Tensor bad = (stored.dones != 0).logical_and(stored.dones != 1);
    if (bad.any().item<bool>())
      fail_input(where, "dones", "0 or 1 at every step (robomimic's done_mode 2)",
                 "the value " + std::to_string(stored.dones.masked_select(bad)[0].item<int64_t>()));
  }
  t.dones = stored.dones.to(torch::kFloat32);
  return t;
}

}  // namespace

std::vector<Trajectory> load_trajectories(const curricula::ResolvedCurriculum& curriculum,
                                          const data::ObsPreprocessing& prep, bool next_obs) {
  std::vector<Trajectory> out;
  for (size_t l = 0; l < curriculum.levels.size(); ++l) {
    for (const auto& ref : curriculum.levels[l].episodes) {
      const curricula::SourceFile& file = *curriculum.files.at(static_cast<size_t>(ref.source));
      if (next_obs && !file.is_robomimic())
        fail_input(file.path(), "next_obs",
                   "a RoboMimic file (BCQ and CQL train on (s, a, r, s') transitions from next_obs/<key>)",
                   "an episode store");
      Trajectory t = load_trajectory(file, ref, prep, next_obs);
      t.source = curriculum.describe(ref);
      t.level = static_cast<int64_t>(l);
      out.push_back(std::move(t));
    }
  }
  if (out.empty()) fail_input(curriculum.name, "levels", "at least one episode", "none");
  return out;
}

std::string describe(const std::vector<Trajectory>& data) {
  int64_t steps = 0;
  double sum = 0, lo = 0, hi = 0;
  std::vector<int64_t> per_level;
  for (size_t i = 0; i < data.size(); ++i) {
    const double r = data[i].ret();
    steps += data[i].length();
    sum += r;
    lo = i ? std::min(lo, r) : r;
    hi = i ? std::max(hi, r) : r;
    if (data[i].level >= static_cast<int64_t>(per_level.size())) per_level.resize(data[i].level + 1, 0);
    per_level[data[i].level] += 1;
  }
  std::string levels;
  for (size_t l = 0; l < per_level.size(); ++l) levels += (l ? ", " : "") + std::to_string(per_level[l]);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%zu trajectories, %lld steps, levels [%s], return mean %.3f (min %.3f, max %.3f)",
                data.size(), static_cast<long long>(steps), levels.c_str(),
                data.empty() ? 0.0 : sum / static_cast<double>(data.size()), lo, hi);
  return buf;
}

}  // namespace cec::baselines
