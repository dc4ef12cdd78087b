// Recording envs: parallel stepping with same-step auto-reset, per-env episode logs, and replay.
#include "cec/rl/recording_envs.h"

#include <cmath>
#include <cstring>

#include "cec/core/error.h"
#include "cec/core/rng.h"

namespace cec::rl {

RecordingEnvs::RecordingEnvs(const Factory& make_env, int num_envs, int threads, uint64_t seed, std::string field)
    : seed_(seed), field_(std::move(field)) {
  check(num_envs >= 1 && threads >= 1, "RecordingEnvs: num_envs and threads must be >= 1");
  for (int i = 0; i < num_envs; ++i) {
    envs_.push_back(make_env(i));
    check(envs_.back() != nullptr, "RecordingEnvs: the env factory returned no env");
  }
  field_index_ = spec().field(field_);
  check(field_index_ >= 0, "RecordingEnvs: the envs have no observation field '" + field_ + "'");
  const auto& f = spec().observations[field_index_];
  check(f.dtype == envs::DType::kUInt8, "RecordingEnvs: field '" + field_ + "' must be uint8");
  std::vector<int64_t> shape{num_envs};
  shape.insert(shape.end(), f.shape.begin(), f.shape.end());
  obs_ = torch::zeros(shape, torch::kUInt8);
  first_ = torch::ones({num_envs}, torch::kBool);
  pool_ = std::make_unique<core::ThreadPool>(threads);
  slots_.resize(num_envs);
  difficulty_ = std::nan("");
}

uint64_t RecordingEnvs::episode_seed(int env, int64_t k) const {
  return core::mix_seed(core::mix_seed(seed_, static_cast<uint64_t>(env)), static_cast<uint64_t>(k));
}

void RecordingEnvs::set_difficulty(double difficulty) { difficulty_ = difficulty; }

void RecordingEnvs::write_obs(int i, const envs::Observation& o) {
  const size_t bytes = spec().observations[field_index_].bytes();
  std::memcpy(obs_.data_ptr<uint8_t>() + bytes * i, o.data(field_index_), bytes);
}

void RecordingEnvs::begin_episode(int i, int64_t k, double difficulty) {
  envs::EpisodeConfig c;
  c.seed = episode_seed(i, k);
  c.difficulty = difficulty;
  const envs::Observation& o = envs_[i]->reset(c);
  PlayedEpisode& e = slots_[i].running;
  e = PlayedEpisode{};
  e.env = i;
  e.env_episode = k;
  e.seed = c.seed;
  e.difficulty = difficulty;
  write_obs(i, o);
  e.obs.push_back(obs_[i].clone());
}

void RecordingEnvs::start() {
  pool_->parallel_for(size(), [&](int64_t i) { begin_episode(static_cast<int>(i), 0, difficulty_); });
  first_.fill_(true);
}

void RecordingEnvs::restart() {
  pool_->parallel_for(size(), [&](int64_t i) {
    begin_episode(static_cast<int>(i), slots_[i].running.env_episode + 1, difficulty_);
  });
  first_.fill_(true);
}

EnvBatchStep RecordingEnvs::step(const torch::Tensor& actions_n) {
  check(actions_n.dim() == 1 && actions_n.size(0) == size(), "RecordingEnvs::step: actions must be [N]");
  const auto a = actions_n.to(torch::kInt64).contiguous();
  const int64_t* ap = a.data_ptr<int64_t>();
  EnvBatchStep out;
  out.raw_reward_n = torch::zeros({size()});
  out.done_n = torch::zeros({size()}, torch::kBool);
  out.success_n = torch::zeros({size()}, torch::kBool);
  float* rp = out.raw_reward_n.data_ptr<float>();
  bool* dp = out.done_n.data_ptr<bool>();
  bool* sp = out.success_n.data_ptr<bool>();
  bool* fp = first_.data_ptr<bool>();
  std::vector<PlayedEpisode> finished(size());
  pool_->parallel_for(size(), [&](int64_t i) {
    envs::check_action(spec(), ap[i], "PPO policy (env " + std::to_string(i) + ")");
    const envs::StepResult r = envs_[i]->step(ap[i]);
    PlayedEpisode& e = slots_[i].running;
    e.actions.push_back(ap[i]);
    e.rewards.push_back(static_cast<float>(r.info.raw_reward));
    e.episode_return += r.info.raw_reward;
    rp[i] = static_cast<float>(r.info.raw_reward);
    dp[i] = r.done;
    sp[i] = r.success;
    fp[i] = r.done;
    if (r.done) {
      e.success = r.success;
      finished[i] = std::move(e);
      begin_episode(static_cast<int>(i), finished[i].env_episode + 1, difficulty_);
    } else {
      write_obs(static_cast<int>(i), *r.obs);
      e.obs.push_back(obs_[i].clone());
    }
  });
  for (int i = 0; i < size(); ++i)
    if (dp[i]) out.finished.push_back(std::move(finished[i]));
  return out;
}

std::vector<RunningEpisodeState> RecordingEnvs::running_state() const {
  std::vector<RunningEpisodeState> s(size());
  for (int i = 0; i < size(); ++i) {
    const auto& e = slots_[i].running;
    s[i] = {e.env_episode, e.difficulty, e.actions};
  }
  return s;
}

void RecordingEnvs::restore(const std::vector<RunningEpisodeState>& state) {
  check(static_cast<int>(state.size()) == size(), "RecordingEnvs::restore: one state per env expected");
  pool_->parallel_for(size(), [&](int64_t i) {
    const auto& s = state[i];
    begin_episode(static_cast<int>(i), s.env_episode, s.difficulty);
    PlayedEpisode& e = slots_[i].running;
    for (int64_t act : s.actions) {
      const envs::StepResult r = envs_[i]->step(act);
      check(!r.done, "RecordingEnvs::restore: env " + std::to_string(i) +
                         " ended its episode while replaying (the env is not deterministic per seed?)");
      e.actions.push_back(act);
      e.rewards.push_back(static_cast<float>(r.info.raw_reward));
      e.episode_return += r.info.raw_reward;
      write_obs(static_cast<int>(i), *r.obs);
      e.obs.push_back(obs_[i].clone());
    }
  });
  for (int i = 0; i < size(); ++i) first_[i] = state[i].actions.empty();
}

}  // namespace cec::rl
