// Agentic Transformer (chain of hindsight, as in the public CEC release) as a baseline Algorithm,
// and its cross-episode evaluation policy in the release's ("release") and a corrected ("corrected")
// mode.
#pragma once
#include <torch/torch.h>

#include <deque>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cec/baselines/rc/dt.h"

namespace cec::baselines::rc {

// The method's name: `method:` in configs, its config section, its runs' and exports' method.
inline constexpr const char* kAtMethod = "at";

struct AtOptions {
  RcModelOptions model = RcModelOptions::at();
  int64_t batch_size = 2;  // Irreversible Path: 1
  RcOptimOptions optim;
  // Chains: episodes_min .. episodes_max trajectories (Irreversible Path 1..3) and the timestep
  // scheme (chain = the release, episode), flat keys of this struct.
  ChainOptions chain;
  // The constant evaluation return (the R* of the evaluation); NaN = the data's best return,
  // taken in prepare() and saved with the checkpoint (see DtOptions::target_return).
  double target_return = std::numeric_limits<double>::quiet_NaN();
  // Finished episodes kept in the evaluation context (release: 3; Irreversible Path 2).
  int64_t eval_context_episodes = 3;
  // Evaluation conditioning, see AtEvalPolicy.
  ReturnMode mode = ReturnMode::kRelease;

  // The Irreversible Path settings: batch 1, chains of 1..3, 2 context episodes.
  static AtOptions irreversible_path();

  template <class V>
  void fields(V& v) {
    v("model", model);
    v("batch_size", batch_size);
    v("optim", optim);
    v("episodes_min", chain.episodes_min);
    v("episodes_max", chain.episodes_max);
    v("timesteps", chain.timesteps);
    v("target_return", target_return);
    v("eval_context_episodes", eval_context_episodes);
    v("mode", mode);
  }
};
void validate(const AtOptions& o, const std::string& where);

class At : public RcAlgorithm {
 public:
  At(const AtOptions& options, uint64_t init_seed);
  std::unique_ptr<eval::EvalPolicy> make_eval_policy(const EvalSettings& settings) const override;
  // batch_size x the mean chain length (episodes_min + episodes_max) / 2 x the mean trajectory length.
  int64_t samples_per_update(const std::vector<Trajectory>& data) const override;
  const AtOptions& options() const { return options_; }

 protected:
  RcBatch sample(const std::vector<Trajectory>& data, core::Rng& rng) const override;

 private:
  AtOptions options_;
};

std::unique_ptr<Algorithm> make_at(const AtOptions& options, uint64_t init_seed);

// AT evaluation, one run at a time (row r depends only on row r). Each step feeds the previous
// step's (a, r, d), at timestep t-1, then (R, s_t) at t (the first step of an episode only
// (R, s_0)); the action is read at s_t (argmax, or a softmax sample from the run's Rng). The
// context of an episode is the run's last eval_context_episodes finished episodes, oldest first.
//
// mode "release" (the release, section 2 evaluation):
//   R = target_return at every step; d = 1[reward so far in the episode >= target_return];
//   timesteps restart at 0 every episode; each finished episode's keys/values are kept as they
//   were computed (with the context of their time) and prepended to the next episodes; the final
//   (a, r, d) of an episode is never fed (pitfall (c)), so a finished episode of T steps holds
//   5T - 3 tokens.
// mode "corrected" (the training semantics):
//   R_t = target_return - reward so far in the episode; d = 0 except at an episode's last step,
//   d = 1[episode return >= target_return]; the final (a, r, d) is part of the context (5T
//   tokens per episode); timesteps continue over the context episodes (oldest at 0) as in
//   training's chain timesteps, or restart per episode with `timesteps: episode`. At every
//   episode start the context is re-encoded from the kept per-step inputs, so its keys/values
//   are those of the chain the model would see in training.
// Beyond n_positions tokens the oldest tokens are dropped; timesteps beyond max_ep_len - 1 are
// clamped to it.
class AtEvalPolicy : public eval::EvalPolicy, public LogitsPolicy {
 public:
  AtEvalPolicy(RcModel model, double target_return, ReturnMode mode, int64_t context_episodes,
               ChainTimesteps timesteps, EvalSettings settings);
  void begin(int64_t runs, int64_t first_run) override;
  torch::Tensor act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& episode_start_r) override;
  void observe(const torch::Tensor& reward_r, const torch::Tensor& done_r) override;
  std::string name() const override { return settings_.label.empty() ? "at" : settings_.label; }

  // For tests and diagnostics: the logits of the last act() [R, n_actions]; the tokens of each
  // finished episode run r keeps (oldest first); the tokens in run r's cache; the R token and
  // the timestep of run r's last state token.
  const torch::Tensor& last_logits() const override { return last_logits_; }
  std::vector<int64_t> context_episode_tokens(int64_t run) const;
  int64_t cache_length(int64_t run) const;
  double last_return_token(int64_t run) const;
  int64_t last_timestep(int64_t run) const;

 private:
  // The inputs of one episode's steps, for re-encoding ("corrected").
  struct Episode {
    std::vector<torch::Tensor> features;  // [width] per step
    std::vector<double> returns, rewards;
    std::vector<int64_t> actions;
    int64_t length() const { return static_cast<int64_t>(actions.size()); }
  };
  struct Run {
    std::deque<GptCache> finished_caches;  // "release"
    std::deque<Episode> finished;          // "corrected"
    Episode current;
    GptCache cache;            // context + the current episode
    int64_t episode_from = 0;  // where the current episode starts in `cache`
    int64_t t = 0, offset = 0;
    int64_t prev_action = -1, prev_done = 0;
    double prev_reward = 0, episode_reward = 0;
    double last_return = 0;
    int64_t last_timestep = 0;
    bool ended = false;  // observe() saw the episode's done; act() starts the next one
  };
  void start_episode(Run& run);
  void finish_episode(Run& run);

  RcModel model_;
  double target_;
  ReturnMode mode_;
  int64_t context_episodes_;
  ChainTimesteps timesteps_;
  EvalSettings settings_;
  std::vector<Run> runs_;
  std::vector<core::Rng> rngs_;
  torch::Tensor last_logits_;
};

}  // namespace cec::baselines::rc
