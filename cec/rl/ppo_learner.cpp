// The PPO run loop: rollouts with batched inference, recurrent PPO updates over BPTT chunks,
// recording of finished episodes, checkpoints that keep the store and the agent consistent.
#include "cec/rl/ppo_learner.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "cec/core/csv.h"
#include "cec/core/error.h"
#include "cec/core/fs.h"
#include "cec/core/zip_check.h"
#include "cec/core/tensorboard.h"
#include "cec/io/episode_store.h"
#include "cec/rl/learning_curve.h"
#include "cec/rl/ppo_loss.h"
#include "envs/wrappers.h"
#include "models/seeded_init.h"

namespace cec::rl {

namespace {
// The checkpoint keeps the history as float64 [updates, kStatsCols]: UpdateStats::values(), then
// zeros (one spare column, so that checkpoints of this layout stay readable both ways).
constexpr int64_t kStatsCols = 15;

double secs_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
}  // namespace

std::string UpdateStats::csv_header() {
  std::string h;
  UpdateStats().fields([&](const char* name, const auto&, Scalar) { h += (h.empty() ? "" : ",") + std::string(name); });
  return h;
}

std::string UpdateStats::csv() const {
  std::string o;
  fields([&](const char*, const auto& x, Scalar) {
    if (!o.empty()) o += ",";
    if constexpr (std::is_floating_point_v<std::decay_t<decltype(x)>>)
      o += core::csv_number(x);
    else
      o += std::to_string(x);
  });
  return o;
}

std::vector<double> UpdateStats::values() const {
  std::vector<double> v;
  fields([&](const char*, const auto& x, Scalar) { v.push_back(static_cast<double>(x)); });
  return v;
}

UpdateStats UpdateStats::from_values(const double* v) {
  UpdateStats s;
  size_t c = 0;
  s.fields([&](const char*, auto& x, Scalar) { x = static_cast<std::remove_reference_t<decltype(x)>>(v[c++]); });
  return s;
}

size_t UpdateStats::columns() { return UpdateStats().values().size(); }

PpoLearner::PpoLearner(const PpoOptions& options, const std::string& run_dir, const std::string& where)
    : options_(options), where_(where), paths_{run_dir}, rng_(core::mix_seed(options.seed, 0x9e0)) {
  validate(options_, where_);
  plan_ = plan_levels(options_, where_);
  envs::maze::MazeEnvOptions env_opts = options_.env;
  env_opts.difficulty = plan_.difficulty.front();
  const std::string w = where_;
  envs_ = std::make_unique<RecordingEnvs>([env_opts, w](int) { return envs::maze::make_env(env_opts, w); },
                                          options_.num_envs, options_.env_threads, options_.seed,
                                          core::enum_name(options_.env.observation));
  PolicyArch arch;
  arch.field = core::enum_name(options_.env.observation);  // the field's key is the mode's name
  arch.obs_shape = envs_->spec().observations[envs_->spec().field(arch.field)].shape;
  arch.num_actions = envs_->spec().action.num_actions;
  arch.hidden = options_.hidden;
  arch.impala = options_.impala;
  arch.symbolic = options_.symbolic;
  arch.task = options_.env.task;
  arch.difficulty = plan_.difficulty.front();
  // The initial weights come from the run seed, not from the global torch generator's history.
  policy_ = models::seeded_init(options_.seed, [&] { return std::make_unique<PpoPolicy>(arch, build_actor_critic(arch)); });
  optimizer_ = std::make_unique<torch::optim::Adam>(
      policy_->net()->parameters(), torch::optim::AdamOptions(options_.lr).eps(options_.adam_eps));
  h_nh_ = policy_->initial_state(options_.num_envs);
}

PpoLearner::~PpoLearner() = default;

void PpoLearner::begin_level(int level) {
  level_ = level;
  level_frames_ = 0;
  envs_->set_difficulty(plan_.difficulty[level]);
  policy_->arch().difficulty = plan_.difficulty[level];
  h_nh_ = policy_->initial_state(options_.num_envs);
}

void PpoLearner::run(bool resume, const std::function<void(const UpdateStats&)>& on_update) {
  core::ensure_dir(paths_.dir);
  const bool has_ckpt = core::file_exists(paths_.checkpoint());
  if (resume && has_ckpt) {
    load_checkpoint();
  } else {
    if (has_ckpt || (io::is_episode_store(paths_.episodes()) && io::EpisodeReader(paths_.episodes()).size() > 0))
      fail_input(paths_.dir, "run folder",
                 resume ? "a checkpoint.pt to resume from (the folder holds episodes but no checkpoint)"
                        : "an empty or new folder (pass --resume to continue the run in it)",
                 "an existing run");
    begin_level(0);
    envs_->start();
    if (options_.record) writer_ = std::make_unique<io::EpisodeWriter>(paths_.episodes());
    save_checkpoint();
  }
  stop_ = false;
  if (options_.tensorboard) {
    // A new events file; the updates a killed run logged after its checkpoint are played again,
    // so TensorBoard is told to drop the earlier files' scalars beyond the checkpoint's frames.
    tensorboard_ = std::make_unique<core::TensorboardWriter>(paths_.dir);
    tensorboard_->restart(frames_ + 1);
  }
  const int L = static_cast<int>(plan_.difficulty.size());
  while (level_ < L) {
    while (level_frames_ < plan_.frames[level_] && !stop_) {
      history_.push_back(update_once());
      write_tensorboard(history_.back());
      if (on_update) on_update(history_.back());
      if (update_ % options_.checkpoint_every == 0) save_checkpoint();
    }
    if (stop_) break;
    policy_->save(paths_.level_policy(level_));
    if (level_ + 1 < L) {
      begin_level(level_ + 1);
      envs_->restart();
    } else {
      ++level_;
    }
    save_checkpoint();
  }
  if (level_ >= L) policy_->save(paths_.final_policy());
  save_checkpoint();
  if (writer_) writer_->close();
  if (!already_recorded_.empty())
    spdlog::warn("{}: {} recorded episodes of the killed run were not played again after resume (the resumed run "
                 "diverged: same thread count and device are needed for exact resume)",
                 paths_.dir, already_recorded_.size());
}

UpdateStats PpoLearner::update_once() {
  const auto t0 = std::chrono::steady_clock::now();
  const int64_t T = options_.rollout, N = options_.num_envs;
  const auto& arch = policy_->arch();
  RolloutStorage storage(T, N, arch.obs_shape, torch::kUInt8, arch.hidden, options_.bptt);
  UpdateStats stats;
  stats.level = level_;
  stats.difficulty = plan_.difficulty[level_];
  double sum_return = 0, sum_len = 0, successes = 0;
  auto& net = policy_->net();
  net->eval();
  for (int64_t t = 0; t < T; ++t) {
    const auto obs = envs_->obs().clone();
    const auto first = envs_->first().clone();
    torch::Tensor actions, logp, values, h_next;
    auto c0 = std::chrono::steady_clock::now();
    {
      torch::NoGradGuard no_grad;
      auto s = net->step(obs, h_nh_, first);
      actions = sample_actions(s.logits_na, rng_);
      logp = torch::log_softmax(s.logits_na, 1).gather(1, actions.unsqueeze(1)).squeeze(1);
      values = s.value_n;
      h_next = s.h_nh;
    }
    auto c1 = std::chrono::steady_clock::now();
    auto res = envs_->step(actions);
    auto c2 = std::chrono::steady_clock::now();
    stats.inference_seconds += secs_between(c0, c1);
    stats.env_seconds += secs_between(c1, c2);
    frames_ += N;
    level_frames_ += N;
    auto reward = res.raw_reward_n;
    if (options_.reward_shaping) {
      reward = reward.clone();
      float* rp = reward.data_ptr<float>();
      for (int64_t i = 0; i < N; ++i) rp[i] = static_cast<float>(envs::shape_reward(rp[i]));
    }
    storage.insert(t, obs, first, h_nh_, actions, logp, values, reward, res.done_n.to(torch::kFloat32));
    h_nh_ = h_next;
    for (auto& e : res.finished) {
      ++stats.episodes;
      sum_return += e.episode_return;
      sum_len += static_cast<double>(e.length());
      successes += e.success ? 1 : 0;
      record(std::move(e));
    }
    stats.record_seconds += secs_between(c2, std::chrono::steady_clock::now());
  }
  {
    torch::NoGradGuard no_grad;
    auto s = net->step(envs_->obs(), h_nh_, envs_->first());
    storage.compute_returns(s.value_n, options_.gamma, options_.lambda);
  }
  const auto l0 = std::chrono::steady_clock::now();
  learn(storage, stats);
  stats.learn_seconds = secs_between(l0, std::chrono::steady_clock::now());
  ++update_;
  stats.update = update_;
  stats.frames = frames_;
  if (stats.episodes > 0) {
    stats.success_rate = successes / stats.episodes;
    stats.mean_return = sum_return / stats.episodes;
    stats.mean_length = sum_len / stats.episodes;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats.fps = secs > 0 ? double(T * N) / secs : 0;
  policy_->arch().frames = frames_;
  return stats;
}

void PpoLearner::learn(RolloutStorage& storage, UpdateStats& stats) {
  auto& net = policy_->net();
  net->train();
  const int64_t C = storage.num_chunks();
  const int M = options_.minibatches;
  PpoLossOptions lo;
  lo.clip = options_.clip;
  lo.value_clip = options_.value_clip;
  lo.value_coef = options_.value_coef;
  lo.entropy_coef = options_.entropy_coef;
  std::vector<int64_t> ids(C);
  double n = 0;
  for (int epoch = 0; epoch < options_.epochs; ++epoch) {
    for (int64_t i = 0; i < C; ++i) ids[i] = i;
    for (int64_t i = C - 1; i > 0; --i) std::swap(ids[i], ids[rng_.uniform_int(0, i)]);
    for (int m = 0; m < M; ++m) {
      const int64_t b0 = C * m / M, b1 = C * (m + 1) / M;
      const std::vector<int64_t> pick(ids.begin() + b0, ids.begin() + b1);
      const ChunkBatch b = storage.gather(pick);
      auto un = net->unroll(b.obs_tn, b.h0_nh, b.first_tn);
      const auto logp_tba = torch::log_softmax(un.logits_tna, 2);
      const auto new_logp = logp_tba.gather(2, b.actions_tn.unsqueeze(2)).squeeze(2);
      const auto entropy = -(logp_tba.exp() * logp_tba).sum(2);
      auto adv = b.advantages_tn;
      if (options_.normalise_advantages) adv = (adv - adv.mean()) / (adv.std(false) + 1e-8);
      auto terms = ppo_loss(new_logp.flatten(), b.old_logp_tn.flatten(), adv.flatten(), un.values_tn.flatten(),
                            b.old_values_tn.flatten(), b.returns_tn.flatten(), entropy.flatten(), lo);
      const double total = terms.total.item<double>();
      if (!std::isfinite(total))
        throw Error(paths_.dir + ": non-finite PPO loss at update " + std::to_string(update_ + 1) + " (epoch " +
                    std::to_string(epoch) + ", minibatch " + std::to_string(m) + ")");
      optimizer_->zero_grad();
      terms.total.backward();
      torch::nn::utils::clip_grad_norm_(net->parameters(), options_.max_grad_norm);
      optimizer_->step();
      stats.policy_loss += terms.policy.item<double>();
      stats.value_loss += terms.value.item<double>();
      stats.entropy += terms.entropy.item<double>();
      stats.approx_kl += terms.approx_kl;
      stats.clip_fraction += terms.clip_fraction;
      n += 1;
    }
  }
  stats.policy_loss /= n, stats.value_loss /= n, stats.entropy /= n, stats.approx_kl /= n, stats.clip_fraction /= n;
}

void PpoLearner::record(PlayedEpisode&& e) {
  if (!writer_) return;
  if (already_recorded_.erase({e.env, e.env_episode})) return;
  io::Episode ep;
  ep.info.task = options_.env.task;
  ep.info.difficulty = e.difficulty;
  ep.info.stage_update = update_;
  ep.info.stage_frames = frames_;
  ep.info.episode_return = e.episode_return;
  ep.info.success = e.success;
  ep.info.seed = static_cast<int64_t>(e.seed);
  ep.info.extra["env"] = int64_t(e.env);
  ep.info.extra["env_episode"] = e.env_episode;
  ep.info.extra["level"] = int64_t(level_);
  const int64_t T = e.length();
  ep.obs[envs_->field()] = torch::stack(e.obs);
  ep.actions = torch::tensor(e.actions, torch::kInt64);
  ep.rewards = torch::from_blob(e.rewards.data(), {T}, torch::kFloat32).clone();
  ep.dones = torch::zeros({T}, torch::kBool);
  ep.dones[T - 1] = true;
  writer_->append(ep);
}

void PpoLearner::save_checkpoint() {
  torch::serialize::OutputArchive ar;
  write_arch(ar, policy_->arch());
  torch::serialize::OutputArchive model, optim;
  policy_->net()->save(model);
  ar.write("model", model);
  optimizer_->save(optim);
  ar.write("optimizer", optim);
  ar.write("run.update", c10::IValue(update_));
  ar.write("run.frames", c10::IValue(frames_));
  ar.write("run.level", c10::IValue(int64_t(level_)));
  ar.write("run.level_frames", c10::IValue(level_frames_));
  ar.write("run.store_size", c10::IValue(writer_ ? writer_->size() : int64_t(0)));
  ar.write("run.rng", c10::IValue(rng_.state()));
  ar.write("run.num_envs", c10::IValue(int64_t(options_.num_envs)));
  ar.write("run.h", h_nh_);
  check(UpdateStats::columns() <= kStatsCols, "UpdateStats has more columns than the checkpoint's history");
  auto hist = torch::zeros({int64_t(history_.size()), kStatsCols}, torch::kFloat64);
  for (size_t i = 0; i < history_.size(); ++i) {
    const auto r = history_[i].values();
    for (size_t c = 0; c < r.size(); ++c) hist[i][c] = r[c];
  }
  ar.write("run.history", hist);
  const auto running = envs_->running_state();
  for (size_t i = 0; i < running.size(); ++i) {
    const std::string k = "env." + std::to_string(i);
    ar.write(k + ".episode", c10::IValue(running[i].env_episode));
    ar.write(k + ".difficulty", c10::IValue(running[i].difficulty));
    ar.write(k + ".actions", torch::tensor(running[i].actions, torch::kInt64));
  }
  // The store is made durable before the checkpoint that counts its episodes.
  core::atomic_write_archive(paths_.checkpoint(), ar);
  write_metrics();
}

void PpoLearner::load_checkpoint() {
  const std::string& path = paths_.checkpoint();
  torch::serialize::InputArchive ar = core::load_verified_archive(path, "a cec PPO checkpoint (torch archive)");
  const PolicyArch arch = read_arch(ar, path);
  const auto& cur = policy_->arch();
  if (arch.field != cur.field || arch.obs_shape != cur.obs_shape || arch.num_actions != cur.num_actions ||
      arch.hidden != cur.hidden)
    fail_input(path, "arch", "the architecture of the config (" + cur.field + ", hidden " + std::to_string(cur.hidden) + ")",
               "another one (" + arch.field + ", hidden " + std::to_string(arch.hidden) + ")");
  auto get = [&](const std::string& key) {
    c10::IValue v;
    if (!ar.try_read(key, v)) fail_input(path, key, "a PPO run checkpoint entry", "nothing");
    return v;
  };
  auto get_tensor = [&](const std::string& key) {
    torch::Tensor t;
    if (!ar.try_read(key, t)) fail_input(path, key, "a PPO run checkpoint tensor", "nothing");
    return t;
  };
  const int64_t num_envs = get("run.num_envs").toInt();
  if (num_envs != options_.num_envs)
    fail_input(where_, "num_envs", std::to_string(num_envs) + " (the checkpointed run's)", std::to_string(options_.num_envs));
  torch::serialize::InputArchive model, optim;
  ar.read("model", model);
  policy_->net()->load(model);
  ar.read("optimizer", optim);
  optimizer_->load(optim);
  policy_->arch().difficulty = arch.difficulty;
  policy_->arch().frames = arch.frames;
  update_ = get("run.update").toInt();
  frames_ = get("run.frames").toInt();
  level_ = static_cast<int>(get("run.level").toInt());
  level_frames_ = get("run.level_frames").toInt();
  const int64_t store_size = get("run.store_size").toInt();
  rng_.set_state(get("run.rng").toStringRef());
  h_nh_ = get_tensor("run.h");
  const auto hist = get_tensor("run.history").contiguous();
  if (hist.dim() != 2 || hist.size(1) != kStatsCols || hist.scalar_type() != torch::kFloat64)
    fail_input(path, "run.history", "float64 [updates, " + std::to_string(kStatsCols) + "]",
               std::string(c10::toString(hist.scalar_type())) + " " + c10::str(hist.sizes()));
  history_.clear();
  for (int64_t i = 0; i < hist.size(0); ++i) history_.push_back(UpdateStats::from_values(hist.data_ptr<double>() + i * kStatsCols));
  std::vector<RunningEpisodeState> running(num_envs);
  for (int64_t i = 0; i < num_envs; ++i) {
    const std::string k = "env." + std::to_string(i);
    running[i].env_episode = get(k + ".episode").toInt();
    running[i].difficulty = get(k + ".difficulty").toDouble();
    const auto a = get_tensor(k + ".actions").contiguous();
    running[i].actions.assign(a.data_ptr<int64_t>(), a.data_ptr<int64_t>() + a.numel());
  }
  if (level_ < static_cast<int>(plan_.difficulty.size())) envs_->set_difficulty(plan_.difficulty[level_]);
  envs_->restore(running);
  if (!options_.record) return;
  writer_ = std::make_unique<io::EpisodeWriter>(paths_.episodes());
  const int64_t have = writer_->size();
  if (have < store_size)
    fail_input(paths_.episodes(), "episodes", "at least the " + std::to_string(store_size) +
                   " episodes the checkpoint counted", std::to_string(have) + " (the store was altered)");
  if (have > store_size) {
    // Episodes that ended after the checkpoint: the resumed run replays them exactly and skips them.
    io::EpisodeReader reader(paths_.episodes());
    for (int64_t i = store_size; i < have; ++i) {
      const auto& info = reader.info(i);
      already_recorded_.insert({std::get<int64_t>(info.extra.at("env")), std::get<int64_t>(info.extra.at("env_episode"))});
    }
    spdlog::info("{}: resuming at update {}; {} episodes recorded after the checkpoint will not be recorded again",
                 paths_.dir, update_, have - store_size);
  }
}

void PpoLearner::write_tensorboard(const UpdateStats& s) {
  if (!tensorboard_) return;
  std::vector<std::pair<std::string, double>> v;
  s.fields([&](const char*, const auto& x, UpdateStats::Scalar scalar) {
    // metrics.csv writes 0 for an update in which no episode ended; a curve skips it instead.
    if (scalar.tag && (!scalar.per_episode || s.episodes > 0)) v.emplace_back(scalar.tag, static_cast<double>(x));
  });
  tensorboard_->scalars(s.frames, v);
}

void PpoLearner::write_metrics() const {
  std::string text = UpdateStats::csv_header() + "\n";
  for (const auto& s : history_) text += s.csv() + "\n";
  core::atomic_write_text(paths_.metrics(), text);
  if (!history_.empty())
    plot_learning_curve(history_, paths_.curve(), options_.env.task + " (" + core::enum_name(options_.env.observation) + ")");
}

}  // namespace cec::rl
