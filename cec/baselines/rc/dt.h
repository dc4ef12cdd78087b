// Decision Transformer (as in the public CEC release) as a baseline Algorithm, its evaluation
// policy, and the training / evaluation pieces Agentic Transformer (at.h) shares with it.
#pragma once
#include <torch/torch.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cec/baselines/algorithm.h"
#include "cec/baselines/rc/rc_data.h"
#include "cec/baselines/rc/rc_model.h"
#include "cec/train/trainer_options.h"

namespace cec::baselines::rc {

// Section 0's optimisation: AdamW (betas 0.9/0.999, eps 1e-8), linear warm-up from warmup_from to
// lr over warmup_steps, cosine to min_lr at total_steps (the horizon counts the warm-up), then
// min_lr; global grad-norm clip (<= 0 disables).
struct RcOptimOptions {
  double lr = 5e-4;
  double weight_decay = 0.0;
  int64_t warmup_steps = 1000;
  double warmup_from = 1e-5;
  int64_t total_steps = 100000;
  double min_lr = 1e-5;
  double grad_clip = 0.5;

  // The same schedule as train::learning_rate reads it.
  train::TrainerOptions schedule() const;

  template <class V>
  void fields(V& v) {
    v("lr", lr);
    v("weight_decay", weight_decay);
    v("warmup_steps", warmup_steps);
    v("warmup_from", warmup_from);
    v("total_steps", total_steps);
    v("min_lr", min_lr);
    v("grad_clip", grad_clip);
  }
};
void validate(const RcOptimOptions& o, const std::string& where, const std::string& prefix = "optim.");

// What DT and AT share: one RcModel trained with the masked action cross-entropy, the evaluation
// target return, and the checkpoint entries "model", "optimizer", "step", "target_return".
class RcAlgorithm : public Algorithm {
 public:
  // Builds the model inside models::seeded_init(init_seed, ...).
  RcAlgorithm(std::string method, const RcModelOptions& model, const RcOptimOptions& optim, double target_return,
              uint64_t init_seed);

  std::string method() const override { return method_; }
  // Takes the evaluation target: the configured target_return, or (NaN) the largest trajectory
  // return of the data.
  void prepare(const std::vector<Trajectory>& data) override;
  // Metrics: loss, acc (masked, unlike the release's log), lr, grad_norm.
  std::map<std::string, double> update(const std::vector<Trajectory>& data, core::Rng& rng) override;
  void save(torch::serialize::OutputArchive& archive) const override;
  // A configured (finite) target_return overrides the saved one.
  void load(torch::serialize::InputArchive& archive) override;

  RcModel model() const { return model_; }
  double target_return() const { return target_; }
  int64_t steps_done() const { return step_; }

 protected:
  // The training batch of one update (drawn from rng only).
  virtual RcBatch sample(const std::vector<Trajectory>& data, core::Rng& rng) const = 0;
  // A copy of the model in eval mode for an evaluation policy; fails naming target_return when
  // there is no target yet (neither configured, nor prepared, nor loaded).
  RcModel eval_snapshot() const;

 private:
  std::string method_;
  RcOptimOptions optim_;
  double configured_target_;
  double target_ = std::numeric_limits<double>::quiet_NaN();
  int64_t step_ = 0;
  RcModel model_{nullptr};
  std::unique_ptr<torch::optim::AdamW> optimizer_;
};

// The method's name: `method:` in configs, its config section, its runs' and exports' method.
inline constexpr const char* kDtMethod = "dt";

struct DtOptions {
  RcModelOptions model = RcModelOptions::dt();
  int64_t batch_size = 16;
  RcOptimOptions optim;
  // The constant evaluation return; NaN = the largest trajectory return of the training data,
  // taken in prepare() and saved with the checkpoint. (The release's 4.82 / 0.9869 / 5 are
  // DeepMind Lab's returns and do not carry over to our tasks.)
  double target_return = std::numeric_limits<double>::quiet_NaN();
  // original (the release): the R token is target_return at every step, never decremented.
  // fixed: R_t = target_return - reward received so far in the episode (training's semantics).
  ReturnMode mode = ReturnMode::kRelease;

  template <class V>
  void fields(V& v) {
    v("model", model);
    v("batch_size", batch_size);
    v("optim", optim);
    v("target_return", target_return);
    v("mode", mode);
  }
};
void validate(const DtOptions& o, const std::string& where);

class Dt : public RcAlgorithm {
 public:
  Dt(const DtOptions& options, uint64_t init_seed);
  std::unique_ptr<eval::EvalPolicy> make_eval_policy(const EvalSettings& settings) const override;
  // batch_size x the mean trajectory length.
  int64_t samples_per_update(const std::vector<Trajectory>& data) const override;
  const DtOptions& options() const { return options_; }

 protected:
  RcBatch sample(const std::vector<Trajectory>& data, core::Rng& rng) const override;

 private:
  DtOptions options_;
};

// Validates the options (cec::InputError naming the key) and builds the method.
std::unique_ptr<Algorithm> make_dt(const DtOptions& options, uint64_t init_seed);

// DT evaluation, one run at a time with a per-run KV cache (row r depends only on row r):
// step 0 of an episode feeds [R, s_0], step t feeds [a_{t-1}, R, s_t] (a at timestep t-1, the
// others at t); the action is read at s_t: argmax (greedy) or a sample of the softmax from the
// run's Rng. Every episode starts with an empty cache (episode_start). R per DtOptions::mode.
// Beyond n_positions tokens the oldest cached tokens are dropped (their keys/values as computed);
// timesteps beyond max_ep_len - 1 are clamped to it.
class DtEvalPolicy : public eval::EvalPolicy, public LogitsPolicy {
 public:
  DtEvalPolicy(RcModel model, double target_return, ReturnMode mode, EvalSettings settings);
  void begin(int64_t runs, int64_t first_run) override;
  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& episode_start_r) override;
  void observe(const torch::Tensor& reward_r, const torch::Tensor& done_r) override;
  std::string name() const override { return settings_.label.empty() ? "dt" : settings_.label; }

  // For tests and diagnostics: the logits of the last act() [R, n_actions], the R token it fed
  // and the tokens in run r's cache.
  const torch::Tensor& last_logits() const override { return last_logits_; }
  double last_return_token(int64_t run) const;
  int64_t cache_length(int64_t run) const;

 private:
  struct Run {
    GptCache cache;
    int64_t t = 0;
    int64_t prev_action = -1;
    double episode_reward = 0;
    double last_return = 0;
  };
  RcModel model_;
  double target_;
  ReturnMode mode_;
  EvalSettings settings_;
  std::vector<Run> runs_;
  std::vector<core::Rng> rngs_;
  torch::Tensor last_logits_;
};

// Shared by the DT and AT evaluation policies.
// The state features of every row: obs_r[state key] [R, ...] uint8 -> [R, width]; wrong keys,
// shapes or dtypes are cec::InputError naming `where`.
torch::Tensor eval_state_features(RcModel& model, const std::map<std::string, torch::Tensor>& obs_r, int64_t runs,
                                  const std::string& where);
// One greedy / sampled action from logits [n_actions].
int64_t choose_action(const torch::Tensor& logits_a, bool greedy, core::Rng& rng);
// Feeds tokens_1kw [1, k, width] after `cache`, first dropping the oldest cached tokens that
// would put the sequence over n_positions; returns the hidden states [1, k, width], updates the
// cache and returns the number of tokens dropped in `dropped`.
torch::Tensor feed_tokens(RcModel& model, const torch::Tensor& tokens_1kw, GptCache& cache, int64_t* dropped = nullptr);
// A timestep as a [1, 1] int64 tensor, clamped to the embedding's last row.
torch::Tensor timestep_11(const RcModel& model, int64_t t);

}  // namespace cec::baselines::rc
