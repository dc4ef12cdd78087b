// N environments stepped together on a thread pool, writing into one batched observation buffer
// per field; torch tensors appear only here, at the batch boundary.
//
// Auto-reset convention (same-step, as gym's vector envs of old): when env i ends an episode in
// step(), its reward/done/success/info in the returned batch are those of the finished episode's
// last step, and its observation is already the FIRST observation of its next episode (first[i] is
// true). The last observation of a finished episode is not returned.
//
// Seeds: episode k (k = 0, 1, ...) of env i is reset with seed mix_seed(mix_seed(seed, i), k), so
// every result depends on (seed, i, k) only, never on the thread count or on which thread ran env i.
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
  template <class V>
  void fields(V& v) {
    v("num_envs", num_envs);
    v("threads", threads);
    v("seed", seed);
  }
};

// The batch after reset() or step(). Tensors are owned by the VectorEnv and overwritten in place by
// the next call: clone() what must be kept.
struct VectorBatch {
  std::map<std::string, torch::Tensor> obs;  // field -> [N, ...] in the field's dtype (images uint8 CHW)
  torch::Tensor reward;                      // [N] float32
  torch::Tensor done;                        // [N] bool: episode ended in this step (then auto-reset)
  torch::Tensor success;                     // [N] bool: goal reward obtained in this step
  torch::Tensor timeout;                     // [N] bool: ended by the horizon
  torch::Tensor first;                       // [N] bool: obs is the first of an episode
  std::vector<StepInfo> info;                // [N], as returned by each env's step
  std::vector<int64_t> episode_index;        // [N] k of the episode obs belongs to
};

class VectorEnv {
 public:
  using Factory = std::function<std::unique_ptr<Env>(int index)>;
  VectorEnv(const Factory& make_env, const VectorEnvOptions& options);

  const Spec& spec() const { return envs_.front()->spec(); }
  int size() const { return static_cast<int>(envs_.size()); }
  Env& env(int i) { return *envs_[i]; }

  // Resets every env to its episode 0 (and restarts the episode counters).
  const VectorBatch& reset();
  // actions_n: [N] integer tensor (any integer dtype) or a vector of N ints.
  const VectorBatch& step(const torch::Tensor& actions_n);
  const VectorBatch& step(const std::vector<int64_t>& actions);
  // Difficulty used from env i's next reset on (auto-reset or reset()); NaN keeps the current one.
  void set_difficulty(int i, double difficulty);

 private:
  void write_obs(int i, const Observation& o);
  EpisodeConfig next_config(int i);

  VectorEnvOptions options_;
  std::vector<std::unique_ptr<Env>> envs_;
  std::unique_ptr<core::ThreadPool> pool_;
  std::vector<int64_t> next_episode_;
  std::vector<double> difficulty_;
  std::vector<torch::Tensor> obs_buffers_;  // per field [N, ...]
  VectorBatch batch_;
};

}  // namespace cec::envs
