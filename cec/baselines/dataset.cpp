// Loading the baselines' training trajectories.
#include "cec/baselines/dataset.h"

#include <algorithm>
#include <cstdio>
#include <mutex>

#include "cec/core/error.h"

namespace cec::baselines {

namespace {

Trajectory load_robomimic(const curricula::SourceFile& file, const curricula::EpisodeRef& ref,
                          const data::ObsPreprocessing& prep, bool next_obs) {
  io::RoboMimicReadOptions options;
  options.image_chw = true;
  options.lowdim_float32 = true;
  options.next_obs = next_obs;
  io::RoboMimicDemo demo;
  {
    const std::lock_guard<std::mutex> lock(file.robomimic_mutex());
    demo = file.robomimic()->read_demo(ref.name, prep.keys, options);
  }
  const std::string where = file.path() + " " + ref.name;
  const torch::Tensor bad = (demo.dones != 0).logical_and(demo.dones != 1);
  if (bad.any().item<bool>())
    fail_input(where, "dones", "0 or 1 at every step (robomimic's done_mode 2)",
               "the value " + std::to_string(demo.dones.masked_select(bad)[0].item<int64_t>()));
  Trajectory t;
  t.obs = std::move(demo.obs);
  t.next_obs = std::move(demo.next_obs);
  t.actions = demo.actions.to(torch::kFloat32);
  t.rewards = demo.rewards.to(torch::kFloat32);
  t.dones = demo.dones.to(torch::kFloat32);
  return t;
}

Trajectory load_store(const curricula::SourceFile& file, const curricula::EpisodeRef& ref,
                      const data::ObsPreprocessing& prep) {
  data::EpisodeSteps steps = data::load_episode_steps(file, ref, prep);
  Trajectory t;
  t.obs = std::move(steps.obs);
  t.actions = steps.actions;
  t.rewards = file.store()->read_rewards(ref.index).to(torch::kFloat32);
  const std::string where = file.path() + " " + ref.name;
  if (t.rewards.dim() != 1 || t.rewards.size(0) != steps.length)
    fail_input(where, "rewards", "[" + std::to_string(steps.length) + "] (one per action)",
               "[" + std::to_string(t.rewards.numel()) + "]");
  if (!torch::isfinite(t.rewards).all().item<bool>()) fail_input(where, "rewards", "finite values", "NaN or inf");
  t.dones = file.store()->read_dones(ref.index).to(torch::kFloat32);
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
      Trajectory t = file.is_robomimic() ? load_robomimic(file, ref, prep, next_obs) : load_store(file, ref, prep);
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
