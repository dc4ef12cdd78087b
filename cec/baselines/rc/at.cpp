// Agentic Transformer: chain sampling for training, and the evaluation policy that carries the
// last finished episodes of each run as context.
#include "cec/baselines/rc/at.h"

#include <algorithm>
#include <numeric>
#include <utility>

#include "cec/core/error.h"

namespace cec::baselines::rc {

AtOptions AtOptions::irreversible_path() {
  AtOptions o;
  o.batch_size = 1;
  o.chain.episodes_max = 3;
  o.eval_context_episodes = 2;
  return o;
}

void validate(const AtOptions& o, const std::string& where) {
  validate(o.model, where, "model.");
  if (o.model.tokens != RcTokens::kAt)
    fail_input(where, "model.tokens", "at (Agentic Transformer's R, s, a, r, d)",
               std::string("\"") + core::enum_name(o.model.tokens) + "\"");
  if (o.batch_size < 1) fail_input(where, "batch_size", "an integer >= 1", std::to_string(o.batch_size));
  validate(o.optim, where, "optim.");
  validate(o.chain, where);
  if (std::isinf(o.target_return))
    fail_input(where, "target_return", "a finite number, or NaN (= the data's best return)", std::to_string(o.target_return));
  if (o.eval_context_episodes < 0)
    fail_input(where, "eval_context_episodes", "an integer >= 0", std::to_string(o.eval_context_episodes));
}

At::At(const AtOptions& options, uint64_t init_seed)
    : RcAlgorithm(kAtMethod, options.model, options.optim, options.target_return, init_seed), options_(options) {}

RcBatch At::sample(const std::vector<Trajectory>& data, core::Rng& rng) const {
  return sample_at_batch(data, options_.batch_size, model()->state_key(), options_.chain, rng);
}

int64_t At::samples_per_update(const std::vector<Trajectory>& data) const {
  if (data.empty()) return 0;
  double steps = 0;
  for (const auto& t : data) steps += static_cast<double>(t.length());
  const double chain = 0.5 * static_cast<double>(options_.chain.episodes_min + options_.chain.episodes_max);
  return static_cast<int64_t>(
      std::llround(static_cast<double>(options_.batch_size) * chain * steps / static_cast<double>(data.size())));
}

std::unique_ptr<eval::EvalPolicy> At::make_eval_policy(const EvalSettings& settings) const {
  return std::make_unique<AtEvalPolicy>(eval_snapshot(), target_return(), options_.mode,
                                        options_.eval_context_episodes, options_.chain.timesteps, settings);
}

std::unique_ptr<Algorithm> make_at(const AtOptions& options, uint64_t init_seed) {
  validate(options, "at");
  return std::make_unique<At>(options, init_seed);
}

// ---------------------------------------------------------------------------------------------
// AtEvalPolicy

AtEvalPolicy::AtEvalPolicy(RcModel model, double target_return, ReturnMode mode, int64_t context_episodes,
                           ChainTimesteps timesteps, EvalSettings settings)
    : model_(std::move(model)),
      target_(target_return),
      mode_(mode),
      context_episodes_(context_episodes),
      timesteps_(timesteps),
      settings_(std::move(settings)) {
  check(context_episodes_ >= 0, "AtEvalPolicy: context_episodes must be >= 0");
  check(model_->options().tokens == RcTokens::kAt, "AtEvalPolicy: the model must have AT's tokens");
  model_->eval();
}

void AtEvalPolicy::begin(int64_t runs, int64_t first_run) {
  runs_.assign(static_cast<size_t>(runs), Run{});
  rngs_ = eval::run_rngs(settings_.seed, runs, first_run);
  last_logits_ = torch::Tensor();
}

void AtEvalPolicy::start_episode(Run& run) {
  run.cache = GptCache{};
  run.offset = 0;
  if (mode_ == ReturnMode::kRelease) {
    run.cache = GptCache::concat(std::vector<GptCache>(run.finished_caches.begin(), run.finished_caches.end()));
  } else if (!run.finished.empty()) {
    // Re-encode the context as one training chain: full steps, the final (a, r, d) included.
    const int64_t last_row = model_->options().max_ep_len - 1;
    std::vector<torch::Tensor> features, returns, actions, rewards, dones, timesteps;
    for (const auto& e : run.finished) {
      const int64_t T = e.length();
      const double ret = std::accumulate(e.rewards.begin(), e.rewards.end(), 0.0);
      const int64_t base = timesteps_ == ChainTimesteps::kChain ? run.offset : 0;
      features.push_back(torch::stack(e.features));
      returns.push_back(torch::tensor(e.returns, torch::kDouble).to(torch::kFloat));
      actions.push_back(torch::tensor(e.actions, torch::kLong));
      rewards.push_back(torch::tensor(e.rewards, torch::kDouble).to(torch::kFloat));
      auto d = torch::zeros({T}, torch::kLong);
      d[T - 1] = ret >= target_ ? 1 : 0;
      dones.push_back(d);
      timesteps.push_back((torch::arange(T, torch::kLong) + base).clamp_max(last_row));
      run.offset += T;
    }
    if (timesteps_ != ChainTimesteps::kChain) run.offset = 0;
    RcSteps ctx;
    ctx.returns = torch::cat(returns).unsqueeze(0);
    ctx.actions = torch::cat(actions).unsqueeze(0);
    ctx.rewards = torch::cat(rewards).unsqueeze(0);
    ctx.dones = torch::cat(dones).unsqueeze(0);
    ctx.timesteps = torch::cat(timesteps).unsqueeze(0);
    ctx.mask = torch::ones_like(ctx.actions, torch::kBool);
    auto [tokens_1lw, mask_1l] = model_->step_tokens(ctx, torch::cat(features).unsqueeze(0));
    // Room for the episode's first two tokens.
    const int64_t keep = std::min<int64_t>(tokens_1lw.size(1), model_->options().n_positions - 2);
    tokens_1lw = tokens_1lw.slice(1, tokens_1lw.size(1) - keep);
    mask_1l = mask_1l.slice(1, mask_1l.size(1) - keep);
    if (keep > 0) run.cache = model_->transform(tokens_1lw, mask_1l).cache;
  }
  run.episode_from = run.cache.length();
  run.current = Episode{};
  run.t = 0;
  run.prev_action = -1;
  run.prev_reward = 0;
  run.prev_done = 0;
  run.episode_reward = 0;
  run.ended = false;
}

void AtEvalPolicy::finish_episode(Run& run) {
  if (run.t > 0) {
    if (mode_ == ReturnMode::kRelease) {
      run.finished_caches.push_back(run.cache.drop_front(run.episode_from));
      while (static_cast<int64_t>(run.finished_caches.size()) > context_episodes_) run.finished_caches.pop_front();
    } else {
      run.current.rewards.resize(run.current.actions.size(), 0.0);
      run.finished.push_back(std::move(run.current));
      while (static_cast<int64_t>(run.finished.size()) > context_episodes_) run.finished.pop_front();
    }
  }
  run.current = Episode{};
  run.t = 0;
  run.ended = true;
}

torch::Tensor AtEvalPolicy::act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& episode_start_r) {
  torch::NoGradGuard no_grad;
  const int64_t R = static_cast<int64_t>(runs_.size());
  check(R > 0, "AtEvalPolicy::act before begin()");
  if (!episode_start_r.defined() || episode_start_r.sizes() != torch::IntArrayRef({R}) ||
      episode_start_r.scalar_type() != torch::kBool)
    fail_input("AtEvalPolicy::act", "episode_start", "[" + std::to_string(R) + "] bool",
               episode_start_r.defined() ? c10::str(episode_start_r.sizes()) : "undefined");
  const auto features_rw = eval_state_features(model_, obs_r, R, "AtEvalPolicy::act");
  const auto start = episode_start_r.contiguous();
  auto actions = torch::zeros({R}, torch::kLong);
  last_logits_ = torch::zeros({R, model_->options().n_actions});
  for (int64_t r = 0; r < R; ++r) {
    Run& run = runs_[static_cast<size_t>(r)];
    if (start[r].item<bool>() || run.ended) {
      // An episode cut short without a done (e.g. restarted) still counts as finished.
      if (!run.ended) finish_episode(run);
      start_episode(run);
    }
    const double ret = mode_ == ReturnMode::kRelease ? target_ : target_ - run.episode_reward;
    const int64_t ts = run.offset + run.t;
    std::vector<torch::Tensor> tokens;
    if (run.prev_action >= 0) {
      const auto prev_ts = timestep_11(model_, ts - 1);
      tokens.push_back(model_->embed_actions(torch::full({1, 1}, run.prev_action, torch::kLong), prev_ts));
      tokens.push_back(model_->embed_rewards(torch::full({1, 1}, static_cast<float>(run.prev_reward)), prev_ts));
      tokens.push_back(model_->embed_dones(torch::full({1, 1}, run.prev_done, torch::kLong), prev_ts));
    }
    const auto feature_w = features_rw[r];
    tokens.push_back(model_->embed_returns(torch::full({1, 1}, static_cast<float>(ret)), timestep_11(model_, ts)));
    tokens.push_back(model_->embed_states(feature_w.view({1, 1, -1}), timestep_11(model_, ts)));
    int64_t dropped = 0;
    const auto hidden = feed_tokens(model_, torch::cat(tokens, 1), run.cache, &dropped);
    run.episode_from = std::max<int64_t>(0, run.episode_from - dropped);
    const auto logits = model_->action_logits(hidden[0][hidden.size(1) - 1]);
    last_logits_[r].copy_(logits);
    const int64_t a = choose_action(logits, settings_.greedy, rngs_[static_cast<size_t>(r)]);
    actions[r] = a;
    if (mode_ == ReturnMode::kCorrected) {
      run.current.features.push_back(feature_w.clone());
      run.current.returns.push_back(ret);
      run.current.actions.push_back(a);
    }
    run.last_return = ret;
    run.last_timestep = timestep_11(model_, ts).item<int64_t>();
    run.prev_action = a;
    ++run.t;
  }
  return actions;
}

void AtEvalPolicy::observe(const torch::Tensor& reward_r, const torch::Tensor& done_r) {
  const int64_t R = static_cast<int64_t>(runs_.size());
  check(reward_r.defined() && reward_r.numel() == R, "AtEvalPolicy::observe: reward must be [runs]");
  check(done_r.defined() && done_r.numel() == R, "AtEvalPolicy::observe: done must be [runs]");
  const auto rewards = reward_r.to(torch::kDouble).contiguous();
  const auto dones = done_r.to(torch::kBool).contiguous();
  for (int64_t r = 0; r < R; ++r) {
    Run& run = runs_[static_cast<size_t>(r)];
    if (run.ended || run.t == 0) continue;  // no action of this episode awaits its reward
    const double reward = rewards[r].item<double>();
    run.episode_reward += reward;
    run.prev_reward = reward;
    if (mode_ == ReturnMode::kCorrected && run.current.rewards.size() < run.current.actions.size()) run.current.rewards.push_back(reward);
    // The release feeds d = 1[return so far >= target] after every step; training only marks an
    // episode's last step, which the fixed mode writes when the episode is re-encoded.
    run.prev_done = mode_ == ReturnMode::kRelease && run.episode_reward >= target_ ? 1 : 0;
    if (dones[r].item<bool>()) finish_episode(run);
  }
}

std::vector<int64_t> AtEvalPolicy::context_episode_tokens(int64_t run) const {
  const Run& r = runs_.at(static_cast<size_t>(run));
  std::vector<int64_t> out;
  for (const auto& c : r.finished_caches) out.push_back(c.length());
  for (const auto& e : r.finished) out.push_back(5 * e.length());
  return out;
}

int64_t AtEvalPolicy::cache_length(int64_t run) const { return runs_.at(static_cast<size_t>(run)).cache.length(); }

double AtEvalPolicy::last_return_token(int64_t run) const { return runs_.at(static_cast<size_t>(run)).last_return; }

int64_t AtEvalPolicy::last_timestep(int64_t run) const { return runs_.at(static_cast<size_t>(run)).last_timestep; }

}  // namespace cec::baselines::rc
