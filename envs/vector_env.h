// N environments stepped together on a thread pool, writing into one batched observation buffer
// per field; torch tensors appear only here, at the batch boundary. The one batched-env layer of
// the framework: the PPO recorder, the evaluator and `cec bench env` all step through it, so the
// seed rule, the thread pool and the observation copy exist once.
//
// Auto-reset convention (same-step, as gym's vector envs of old): when env i ends an episode in
// step(), its reward/done/success/info in the returned batch are those of the finished episode's
// last step, the episode is listed in `finished`, and its observation is already the FIRST
// observation of its next episode (first[i] is true). The last observation of a finished episode
// is not returned.
//
// Seeds: episode k (k = 0, 1, ...) of env i is reset with seed
// mix_seed(mix_seed(seed, first_index + i), k), so every result depends on (seed, index, k) only,
// never on the thread count, on which thread ran env i, or on how many envs share the batch.
//
// The next-episode hook decides, before every episode of env i (at reset() and after each finished
// episode), whether env i plays it and at which difficulty; an env the hook stops becomes inactive:
// it is not stepped, its action is ignored, its rows keep their last values.
#pragma once
#include <torch/torch.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cec/core/thread_pool.h"
#include "envs/env.h"

namespace cec::envs {

struct VectorEnvOptions {
  int num_envs = 8;
  int threads = 1;  // worker threads of the pool (1 = step on the calling thread)
  uint64_t seed = 0;
  int first_index = 0;  // env i draws the seeds of index first_index + i (one batch of a larger set)
  template <class V>
  void fields(V& v) {
    v("num_envs", num_envs);
    v("threads", threads);
    v("seed", seed);
    v("first_index", first_index);
  }
};

// One episode that ended in the last step().
struct FinishedEpisode {
  int env = 0;            // index in this batch
  int64_t episode = 0;    // k: the env's episode counter
  uint64_t seed = 0;      // its EpisodeConfig seed
  double difficulty = 0;  // the env's difficulty knob for the episode
  double ret = 0;         // sum of the rewards step() returned (shaped, if a wrapper shapes them)
  double raw_return = 0;  // sum of info.raw_reward
  int64_t length = 0;     // agent steps
  bool success = false;
  bool timeout = false;
};

// The batch after reset() or step(). Tensors are owned by the VectorEnv and overwritten in place by
// the next call: clone() what must be kept.
struct VectorBatch {
  std::map<std::string, torch::Tensor> obs;  // field -> [N, ...] in the field's dtype (images uint8 CHW)
  torch::Tensor reward;                      // [N] float32
  torch::Tensor raw_reward;                  // [N] float32, info.raw_reward (before any shaping)
  torch::Tensor done;                        // [N] bool: episode ended in this step (then auto-reset)
  torch::Tensor success;                     // [N] bool: goal reward obtained in this step
  torch::Tensor timeout;                     // [N] bool: ended by the horizon
  torch::Tensor first;                       // [N] bool: obs is the first of an episode
  torch::Tensor active;                      // [N] bool: the env is still playing (see the hook)
  std::vector<StepInfo> info;                // [N], as returned by each env's step
  std::vector<int64_t> episode_index;        // [N] k of the episode obs belongs to
  std::vector<FinishedEpisode> finished;     // episodes that ended in this step, by env index
};

class VectorEnv {
 public:
  using Factory = std::function<std::unique_ptr<Env>(int index)>;
  // Called before episode k of env i (config.seed is already its seed); `last` is the episode env
  // i just finished (nullptr at reset() and restart()). Return false to stop env i; set
  // config.difficulty to choose the level (it starts as set_difficulty's value). Runs on env i's
  // worker thread: it may touch only state of env i.
  using EpisodeHook = std::function<bool(int i, int64_t k, const FinishedEpisode* last, EpisodeConfig& config)>;

  // make_env(i) builds env i (its index in this batch). Every env must have env 0's spec.
  VectorEnv(const Factory& make_env, const VectorEnvOptions& options);

  const Spec& spec() const { return envs_.front()->spec(); }
  int size() const { return static_cast<int>(envs_.size()); }
  Env& env(int i) { return *envs_[i]; }
  const VectorEnvOptions& options() const { return options_; }
  void set_episode_hook(EpisodeHook hook) { hook_ = std::move(hook); }
  int active_count() const;
  // The batch as the last call left it (tensors exist from construction on).
  const VectorBatch& batch() const { return batch_; }

  // Resets every env to its episode 0 (and restarts the episode counters and the activity).
  const VectorBatch& reset();
  // Abandons every running episode (not listed as finished) and starts each env's next episode.
  const VectorBatch& restart();
  // Discrete specs: actions_n [N] of any integer dtype. Continuous specs: [N, dim] floating.
  const VectorBatch& step(const torch::Tensor& actions_n);
  const VectorBatch& step(const std::vector<int64_t>& actions);
  const VectorBatch& step(const std::vector<Action>& actions);
  // Difficulty used from env i's next reset on (auto-reset or reset()); NaN keeps the current one.
  void set_difficulty(int i, double difficulty);
  // Rebuilds env i's running episode without asking the hook: resets it as episode k at
  // `difficulty` and replays `actions` (which must not end it). on_obs(t, result) is called after
  // the reset (t = 0, result nullptr) and after each replayed action (t = 1.., its result), when
  // the batch rows of env i hold that observation. Not thread-safe: call it for one env at a time.
  void replay(int i, int64_t k, double difficulty, const std::vector<Action>& actions,
              const std::function<void(size_t t, const StepResult* result)>& on_obs = {});
  uint64_t episode_seed(int i, int64_t k) const;

 private:
  void write_obs(int i, const Observation& o);
  // Starts env i's episode k (asking the hook); false when the hook stopped the env.
  bool begin_episode(int i, int64_t k, const FinishedEpisode* last, bool ask_hook = true);
  const VectorBatch& step_checked(const std::vector<Action>& actions);

  VectorEnvOptions options_;
  std::vector<std::unique_ptr<Env>> envs_;
  std::unique_ptr<core::ThreadPool> pool_;
  EpisodeHook hook_;
  std::vector<int64_t> next_episode_;
  std::vector<double> difficulty_;  // set_difficulty values
  std::vector<FinishedEpisode> running_;  // per env: the running episode's tallies
  std::vector<char> active_;
  std::vector<torch::Tensor> obs_buffers_;  // per field [N, ...]
  VectorBatch batch_;
};

}  // namespace cec::envs
