// Decision Transformer: the shared RC training step and checkpoint, DT's sampler, and its
// KV-cached evaluation policy.
#include "cec/baselines/rc/dt.h"

#include <algorithm>
#include <utility>

#include "cec/core/error.h"
#include "cec/train/schedule.h"
#include "models/seeded_init.h"

namespace cec::baselines::rc {

namespace {
std::string num(double x) { return std::to_string(x); }

void validate_target(double target, const std::string& where) {
  if (std::isinf(target)) fail_input(where, "target_return", "a finite number, or NaN (= the data's best return)", num(target));
}

// Reads one entry of an archive, turning LibTorch's error into one naming the entry.
template <class Read>
void read_entry(const std::string& method, const std::string& entry, Read&& read) {
  try {
    read();
  } catch (const c10::Error& e) {
    throw Error(method + " checkpoint: entry '" + entry + "': " + e.what_without_backtrace());
  }
}

double mean_length(const std::vector<Trajectory>& data) {
  if (data.empty()) return 0.0;
  double n = 0;
  for (const auto& t : data) n += static_cast<double>(t.length());
  return n / static_cast<double>(data.size());
}
}  // namespace

train::TrainerOptions RcOptimOptions::schedule() const {
  train::TrainerOptions t;
  t.lr = lr;
  t.weight_decay = weight_decay;
  t.warmup_steps = warmup_steps;
  t.warmup_from = warmup_from;
  t.total_steps = total_steps;
  t.min_lr = min_lr;
  t.grad_clip = grad_clip;
  return t;
}

void validate(const RcOptimOptions& o, const std::string& where, const std::string& prefix) {
  auto key = [&](const char* k) { return prefix + k; };
  if (!(o.lr > 0)) fail_input(where, key("lr"), "a number > 0", num(o.lr));
  if (!(o.weight_decay >= 0)) fail_input(where, key("weight_decay"), "a number >= 0", num(o.weight_decay));
  if (o.warmup_steps < 0) fail_input(where, key("warmup_steps"), "an integer >= 0", std::to_string(o.warmup_steps));
  if (!(o.warmup_from >= 0)) fail_input(where, key("warmup_from"), "a number >= 0", num(o.warmup_from));
  if (o.total_steps <= o.warmup_steps)
    fail_input(where, key("total_steps"), "an integer > warmup_steps (" + std::to_string(o.warmup_steps) + ")",
               std::to_string(o.total_steps));
  if (!(o.min_lr >= 0)) fail_input(where, key("min_lr"), "a number >= 0", num(o.min_lr));
  if (std::isnan(o.grad_clip)) fail_input(where, key("grad_clip"), "a number (<= 0 disables clipping)", "NaN");
}

// ---------------------------------------------------------------------------------------------
// RcAlgorithm

RcAlgorithm::RcAlgorithm(std::string method, const RcModelOptions& model, const RcOptimOptions& optim,
                         double target_return, uint64_t init_seed)
    : method_(std::move(method)), optim_(optim), configured_target_(target_return), target_(target_return) {
  model_ = models::seeded_init(init_seed, [&] { return RcModel(model); });
  optimizer_ = std::make_unique<torch::optim::AdamW>(
      model_->parameters(), torch::optim::AdamWOptions(optim_.lr).weight_decay(optim_.weight_decay));
}

void RcAlgorithm::prepare(const std::vector<Trajectory>& data) {
  if (!std::isnan(configured_target_)) {
    target_ = configured_target_;
    return;
  }
  if (data.empty()) fail_input(method_, "target_return", "training data to take the best return from", "no trajectories");
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& t : data) best = std::max(best, trajectory_return(t));
  target_ = best;
}

std::map<std::string, double> RcAlgorithm::update(const std::vector<Trajectory>& data, core::Rng& rng) {
  model_->train();
  const RcBatch batch = sample(data, rng);
  auto gen = torch_generator(rng);
  const auto logits = model_->forward(batch.steps, &gen);
  const auto loss = masked_action_loss(logits, batch.steps.actions, batch.loss_mask);
  const double loss_value = loss.item<double>();
  if (!std::isfinite(loss_value))
    throw Error(method_ + ": non-finite loss " + num(loss_value) + " at step " + std::to_string(step_));
  const double lr = train::learning_rate(optim_.schedule(), step_);
  for (auto& group : optimizer_->param_groups()) static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
  optimizer_->zero_grad();
  loss.backward();
  double grad_norm = 0;
  if (optim_.grad_clip > 0) {
    grad_norm = torch::nn::utils::clip_grad_norm_(model_->parameters(), optim_.grad_clip);
  } else {
    for (const auto& p : model_->parameters())
      if (p.grad().defined()) grad_norm += p.grad().pow(2).sum().item<double>();
    grad_norm = std::sqrt(grad_norm);
  }
  optimizer_->step();
  ++step_;
  return {{"loss", loss_value},
          {"acc", masked_accuracy(logits.detach(), batch.steps.actions, batch.loss_mask)},
          {"lr", lr},
          {"grad_norm", grad_norm}};
}

void RcAlgorithm::save(torch::serialize::OutputArchive& archive) const {
  torch::serialize::OutputArchive model, optimizer;
  model_->save(model);
  optimizer_->save(optimizer);
  archive.write("model", model);
  archive.write("optimizer", optimizer);
  archive.write("step", torch::tensor(step_, torch::kLong));
  archive.write("target_return", torch::tensor(target_, torch::kDouble));
}

void RcAlgorithm::load(torch::serialize::InputArchive& archive) {
  std::vector<std::pair<std::string, std::vector<int64_t>>> shapes;
  for (const auto& p : model_->named_parameters()) shapes.emplace_back(p.key(), p.value().sizes().vec());
  read_entry(method_, "model", [&] {
    torch::serialize::InputArchive sub;
    archive.read("model", sub);
    model_->load(sub);
  });
  // Module::load replaces each tensor without comparing shapes: a checkpoint of other sizes must
  // not pass silently.
  const auto loaded = model_->named_parameters();
  for (const auto& [name, shape] : shapes) {
    const auto got = loaded[name].sizes().vec();
    if (got != shape)
      throw Error(method_ + " checkpoint: entry 'model': parameter '" + name + "' has shape " +
                  c10::str(torch::IntArrayRef(got)) + ", the configured model has " +
                  c10::str(torch::IntArrayRef(shape)));
  }
  read_entry(method_, "optimizer", [&] {
    torch::serialize::InputArchive sub;
    archive.read("optimizer", sub);
    optimizer_->load(sub);
  });
  torch::Tensor step, target;
  read_entry(method_, "step", [&] { archive.read("step", step); });
  read_entry(method_, "target_return", [&] { archive.read("target_return", target); });
  if (step.numel() != 1 || target.numel() != 1)
    throw Error(method_ + " checkpoint: entries 'step' / 'target_return' must be scalars");
  step_ = step.item<int64_t>();
  target_ = std::isnan(configured_target_) ? target.item<double>() : configured_target_;
}

RcModel RcAlgorithm::eval_snapshot() const {
  if (std::isnan(target_))
    fail_input(method_, "target_return", "a number (configured, or taken from the data by prepare() / a checkpoint)",
               "NaN");
  // Built under the init lock (its random init is overwritten right away), so that building it
  // does not disturb other threads' seeded initialisations.
  auto copy = models::seeded_init(0, [&] { return RcModel(model_->options()); });
  torch::NoGradGuard no_grad;
  auto dst = copy->named_parameters();
  for (const auto& p : model_->named_parameters()) dst[p.key()].copy_(p.value());
  auto dst_buffers = copy->named_buffers();
  for (const auto& b : model_->named_buffers()) dst_buffers[b.key()].copy_(b.value());
  copy->eval();
  return copy;
}

// ---------------------------------------------------------------------------------------------
// DT

void validate(const DtOptions& o, const std::string& where) {
  validate(o.model, where, "model.");
  if (o.model.tokens != RcTokens::kDt)
    fail_input(where, "model.tokens", "dt (Decision Transformer's R, s, a)",
               std::string("\"") + core::enum_name(o.model.tokens) + "\"");
  if (o.batch_size < 1) fail_input(where, "batch_size", "an integer >= 1", std::to_string(o.batch_size));
  validate(o.optim, where, "optim.");
  validate_target(o.target_return, where);
}

Dt::Dt(const DtOptions& options, uint64_t init_seed)
    : RcAlgorithm(kDtMethod, options.model, options.optim, options.target_return, init_seed), options_(options) {}

RcBatch Dt::sample(const std::vector<Trajectory>& data, core::Rng& rng) const {
  return sample_dt_batch(data, options_.batch_size, model()->state_key(), rng);
}

int64_t Dt::samples_per_update(const std::vector<Trajectory>& data) const {
  return static_cast<int64_t>(std::llround(static_cast<double>(options_.batch_size) * mean_length(data)));
}

std::unique_ptr<eval::EvalPolicy> Dt::make_eval_policy(const EvalSettings& settings) const {
  return std::make_unique<DtEvalPolicy>(eval_snapshot(), target_return(), options_.mode, settings);
}

std::unique_ptr<Algorithm> make_dt(const DtOptions& options, uint64_t init_seed) {
  validate(options, "dt");
  return std::make_unique<Dt>(options, init_seed);
}

// ---------------------------------------------------------------------------------------------
// Evaluation pieces

torch::Tensor eval_state_features(RcModel& model, const std::map<std::string, torch::Tensor>& obs_r, int64_t runs,
                                  const std::string& where) {
  const auto& spec = model->options().observations.front();
  std::vector<int64_t> want{runs};
  want.insert(want.end(), spec.shape.begin(), spec.shape.end());
  const std::string key = "obs['" + spec.key + "']";
  const auto it = obs_r.find(spec.key);
  if (it == obs_r.end()) fail_input(where, key, c10::str(torch::IntArrayRef(want)) + " uint8", "no such key");
  const auto& x = it->second;
  if (!x.defined() || x.sizes() != torch::IntArrayRef(want) || x.scalar_type() != torch::kByte)
    fail_input(where, key, c10::str(torch::IntArrayRef(want)) + " uint8",
               x.defined() ? c10::str(x.sizes()) + " " + c10::toString(x.scalar_type()) : "undefined");
  // The encoder treats every row on its own, so encoding all rows at once keeps rows independent.
  return model->state_features({{spec.key, x.unsqueeze(1)}}).squeeze(1);
}

int64_t choose_action(const torch::Tensor& logits_a, bool greedy, core::Rng& rng) {
  if (greedy) return logits_a.argmax().item<int64_t>();
  auto gen = torch_generator(rng);
  return torch::multinomial(torch::softmax(logits_a.to(torch::kDouble), -1), 1, false, gen).item<int64_t>();
}

torch::Tensor feed_tokens(RcModel& model, const torch::Tensor& tokens_1kw, GptCache& cache, int64_t* dropped) {
  const int64_t k = tokens_1kw.size(1);
  const int64_t over = std::max<int64_t>(0, cache.length() + k - model->options().n_positions);
  check(over <= cache.length(), "feed_tokens: more new tokens than n_positions");
  if (over > 0) cache = cache.drop_front(over);
  if (dropped) *dropped = over;
  auto out = model->transform(tokens_1kw, torch::ones({1, k}, torch::kBool), cache);
  cache = std::move(out.cache);
  return out.hidden_blw;
}

torch::Tensor timestep_11(const RcModel& model, int64_t t) {
  return torch::full({1, 1}, std::clamp<int64_t>(t, 0, model->options().max_ep_len - 1), torch::kLong);
}

// ---------------------------------------------------------------------------------------------
// DtEvalPolicy

DtEvalPolicy::DtEvalPolicy(RcModel model, double target_return, ReturnMode mode, EvalSettings settings)
    : model_(std::move(model)), target_(target_return), mode_(mode), settings_(std::move(settings)) {
  model_->eval();
}

void DtEvalPolicy::begin(int64_t runs, int64_t first_run) {
  runs_.assign(static_cast<size_t>(runs), Run{});
  rngs_ = eval::run_rngs(settings_.seed, runs, first_run);
  last_logits_ = torch::Tensor();
}

torch::Tensor DtEvalPolicy::act(const std::map<std::string, torch::Tensor>& obs_r, const torch::Tensor& episode_start_r) {
  torch::NoGradGuard no_grad;
  const int64_t R = static_cast<int64_t>(runs_.size());
  check(R > 0, "DtEvalPolicy::act before begin()");
  if (!episode_start_r.defined() || episode_start_r.sizes() != torch::IntArrayRef({R}) ||
      episode_start_r.scalar_type() != torch::kBool)
    fail_input("DtEvalPolicy::act", "episode_start", "[" + std::to_string(R) + "] bool",
               episode_start_r.defined() ? c10::str(episode_start_r.sizes()) : "undefined");
  const auto features_rw = eval_state_features(model_, obs_r, R, "DtEvalPolicy::act");
  const auto start = episode_start_r.contiguous();
  auto actions = torch::zeros({R}, torch::kLong);
  last_logits_ = torch::zeros({R, model_->options().n_actions});
  for (int64_t r = 0; r < R; ++r) {
    Run& run = runs_[static_cast<size_t>(r)];
    if (start[r].item<bool>()) run = Run{};
    const double ret = mode_ == ReturnMode::kRelease ? target_ : target_ - run.episode_reward;
    const auto ret_11 = torch::full({1, 1}, static_cast<float>(ret));
    std::vector<torch::Tensor> tokens;
    if (run.prev_action >= 0)
      tokens.push_back(
          model_->embed_actions(torch::full({1, 1}, run.prev_action, torch::kLong), timestep_11(model_, run.t - 1)));
    tokens.push_back(model_->embed_returns(ret_11, timestep_11(model_, run.t)));
    tokens.push_back(model_->embed_states(features_rw[r].view({1, 1, -1}), timestep_11(model_, run.t)));
    const auto hidden = feed_tokens(model_, torch::cat(tokens, 1), run.cache);
    const auto logits = model_->action_logits(hidden[0][hidden.size(1) - 1]);
    last_logits_[r].copy_(logits);
    const int64_t a = choose_action(logits, settings_.greedy, rngs_[static_cast<size_t>(r)]);
    actions[r] = a;
    run.last_return = ret;
    run.prev_action = a;
    ++run.t;
  }
  return actions;
}

void DtEvalPolicy::observe(const torch::Tensor& reward_r, const torch::Tensor& done_r) {
  const int64_t R = static_cast<int64_t>(runs_.size());
  check(reward_r.defined() && reward_r.numel() == R, "DtEvalPolicy::observe: reward must be [runs]");
  const auto rewards = reward_r.to(torch::kDouble).contiguous();
  for (int64_t r = 0; r < R; ++r) runs_[static_cast<size_t>(r)].episode_reward += rewards[r].item<double>();
  (void)done_r;  // the next act() has episode_start for these runs and clears their cache
}

double DtEvalPolicy::last_return_token(int64_t run) const { return runs_.at(static_cast<size_t>(run)).last_return; }

int64_t DtEvalPolicy::cache_length(int64_t run) const { return runs_.at(static_cast<size_t>(run)).cache.length(); }

}  // namespace cec::baselines::rc
