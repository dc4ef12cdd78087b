// The PPO source-agent run: learn on a maze task level by level, record every finished episode
// with its learning stage into the run's episode store, checkpoint so that a killed run resumes
// with the same data (no episode missing or duplicated). Run folder layout in docs/ppo.md.
#pragma once
#include <torch/torch.h>

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cec/core/rng.h"
#include "cec/rl/ppo_options.h"
#include "cec/rl/ppo_policy.h"
#include "cec/rl/recording_envs.h"
#include "cec/rl/rollout_storage.h"

namespace cec::io {
class EpisodeWriter;
}
namespace cec::core {
class TensorboardWriter;
}

namespace cec::rl {

// One row of <run>/metrics.csv: the state after an update, over the episodes that ended in it.
struct UpdateStats {
  int64_t update = 0, frames = 0;
  int level = 0;
  double difficulty = 0;
  int64_t episodes = 0;  // episodes that ended during this update's rollout
  double success_rate = 0, mean_return = 0, mean_length = 0;
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double fps = 0;  // frames per second of this update, end to end (env + inference + learning)
  // Wall-clock split of this update (not saved in metrics.csv).
  double env_seconds = 0, inference_seconds = 0, learn_seconds = 0, record_seconds = 0;

  // Where a column goes besides metrics.csv: its TensorBoard tag (none: not a scalar there), and
  // whether it is a mean over the update's episodes (not logged when none ended; the CSV has 0).
  struct Scalar {
    const char* tag = nullptr;
    bool per_episode = false;
  };
  // The saved columns, in metrics.csv order (also the checkpoint's history columns):
  // v(column name, member, Scalar). Every writer and reader of them iterates this one list.
  template <class V>
  void fields(V&& v) { fields_of(*this, v); }
  template <class V>
  void fields(V&& v) const { fields_of(*this, v); }

  std::string csv() const;
  static std::string csv_header();
  // The saved columns as numbers, and back (integer columns truncated); columns() of them.
  std::vector<double> values() const;
  static UpdateStats from_values(const double* v);
  static size_t columns();

 private:
  template <class Self, class V>
  static void fields_of(Self& s, V& v) {
    v("update", s.update, Scalar{});
    v("frames", s.frames, Scalar{});
    v("level", s.level, Scalar{});
    v("difficulty", s.difficulty, Scalar{"ppo/difficulty"});
    v("episodes", s.episodes, Scalar{});
    v("success_rate", s.success_rate, Scalar{"ppo/success_rate", true});
    v("mean_return", s.mean_return, Scalar{"ppo/mean_return", true});
    v("mean_length", s.mean_length, Scalar{"ppo/mean_length", true});
    v("policy_loss", s.policy_loss, Scalar{"ppo/policy_loss"});
    v("value_loss", s.value_loss, Scalar{"ppo/value_loss"});
    v("entropy", s.entropy, Scalar{"ppo/entropy"});
    v("approx_kl", s.approx_kl, Scalar{"ppo/approx_kl"});
    v("clip_fraction", s.clip_fraction, Scalar{"ppo/clip_fraction"});
    v("fps", s.fps, Scalar{"ppo/frames_per_s"});
  }
};

struct RunPaths {
  std::string dir;
  std::string episodes() const { return dir + "/episodes"; }
  std::string checkpoint() const { return dir + "/checkpoint.pt"; }
  std::string metrics() const { return dir + "/metrics.csv"; }
  std::string curve() const { return dir + "/learning_curve.png"; }
  std::string level_policy(int level) const { return dir + "/policy_level" + std::to_string(level) + ".pt"; }
  std::string final_policy() const { return dir + "/policy_final.pt"; }
};

class PpoLearner {
 public:
  // `where` names the config source in errors. Nothing is touched on disk until run().
  PpoLearner(const PpoOptions& options, const std::string& run_dir, const std::string& where);
  ~PpoLearner();

  // Trains through every level; with `resume`, continues from <run>/checkpoint.pt when it exists
  // (an error when the run folder holds data but no checkpoint). on_update runs after every update.
  void run(bool resume, const std::function<void(const UpdateStats&)>& on_update = {});
  // Stops run() after the update in progress (the next checkpoint is written first).
  void request_stop() { stop_ = true; }

  const std::vector<UpdateStats>& history() const { return history_; }
  const RunPaths& paths() const { return paths_; }
  PpoPolicy& policy() { return *policy_; }

 private:
  UpdateStats update_once();
  void learn(RolloutStorage& storage, UpdateStats& stats);
  void record(PlayedEpisode&& e);
  void save_checkpoint();
  void load_checkpoint();
  void write_metrics() const;
  void write_tensorboard(const UpdateStats& s);
  void begin_level(int level);

  PpoOptions options_;
  std::string where_;
  RunPaths paths_;
  LevelPlan plan_;
  std::unique_ptr<RecordingEnvs> envs_;
  std::unique_ptr<PpoPolicy> policy_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  std::unique_ptr<io::EpisodeWriter> writer_;
  std::unique_ptr<core::TensorboardWriter> tensorboard_;
  core::Rng rng_;
  torch::Tensor h_nh_;
  int level_ = 0;
  int64_t update_ = 0, frames_ = 0, level_frames_ = 0;
  // Episodes (env, env_episode) already in the store beyond the checkpoint: the resumed run
  // plays them again and must not record them twice.
  std::set<std::pair<int64_t, int64_t>> already_recorded_;
  std::vector<UpdateStats> history_;
  bool stop_ = false;
};

}  // namespace cec::rl
