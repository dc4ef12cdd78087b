// Recording envs: episode logs on top of the vector env's stepping, and replay after a resume.
#include "cec/rl/recording_envs.h"

#include <cmath>

#include "cec/core/error.h"

namespace cec::rl {

RecordingEnvs::RecordingEnvs(const Factory& make_env, int num_envs, int threads, uint64_t seed, std::string field)
    : envs_(make_env, envs::VectorEnvOptions{num_envs, threads, seed, 0}), field_(std::move(field)) {
  const int f = spec().field(field_);
  check(f >= 0, "RecordingEnvs: the envs have no observation field '" + field_ + "'");
  check(spec().observations[f].dtype == core::DType::kUInt8, "RecordingEnvs: field '" + field_ + "' must be uint8");
  check(!spec().action.continuous(), "RecordingEnvs: PPO needs discrete actions");
  slots_.resize(num_envs);
  difficulty_ = std::nan("");
  // Every episode start (reset, restart, auto-reset): hand the ended one over, open a new log.
  envs_.set_episode_hook([this](int i, int64_t k, const envs::FinishedEpisode* last, envs::EpisodeConfig& c) {
    Slot& s = slots_[i];
    if (last) {
      s.finished = std::move(s.running);
      s.ended = true;
    }
    s.running = PlayedEpisode{};
    s.running.env = i;
    s.running.env_episode = k;
    s.running.seed = c.seed;
    s.running.difficulty = difficulty_;
    return true;
  });
  obs_ = envs_.batch().obs.at(field_);
  first_ = envs_.batch().first;
}

uint64_t RecordingEnvs::episode_seed(int env, int64_t k) const { return envs_.episode_seed(env, k); }

void RecordingEnvs::set_difficulty(double difficulty) {
  difficulty_ = difficulty;
  for (int i = 0; i < size(); ++i) envs_.set_difficulty(i, difficulty);
}

void RecordingEnvs::log_obs() {
  for (int i = 0; i < size(); ++i) slots_[i].running.obs.push_back(obs_[i].clone());
}

void RecordingEnvs::start() {
  envs_.reset();
  log_obs();
}

void RecordingEnvs::restart() {
  envs_.restart();
  log_obs();
}

EnvBatchStep RecordingEnvs::step(const torch::Tensor& actions_n) {
  check(actions_n.dim() == 1 && actions_n.size(0) == size(), "RecordingEnvs::step: actions must be [N]");
  const auto a = actions_n.to(torch::kInt64).contiguous();
  const int64_t* ap = a.data_ptr<int64_t>();
  for (int i = 0; i < size(); ++i) envs::check_action(spec(), ap[i], "PPO policy (env " + std::to_string(i) + ")");
  for (int i = 0; i < size(); ++i) slots_[i].running.actions.push_back(ap[i]);
  const envs::VectorBatch& b = envs_.step(a);
  EnvBatchStep out;
  out.raw_reward_n = b.raw_reward.clone();
  out.done_n = b.done.clone();
  out.success_n = b.success.clone();
  const bool* sp = b.success.data_ptr<bool>();
  for (int i = 0; i < size(); ++i) {
    Slot& s = slots_[i];
    PlayedEpisode& e = s.ended ? s.finished : s.running;
    e.rewards.push_back(static_cast<float>(b.info[i].raw_reward));
    e.episode_return += b.info[i].raw_reward;
    if (!s.ended) continue;
    e.success = sp[i];
    out.finished.push_back(std::move(e));
    s.ended = false;
  }
  log_obs();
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
  for (int i = 0; i < size(); ++i) {
    const auto& st = state[i];
    PlayedEpisode& e = slots_[i].running;
    e = PlayedEpisode{};
    e.env = i;
    e.env_episode = st.env_episode;
    e.seed = envs_.episode_seed(i, st.env_episode);
    e.difficulty = st.difficulty;
    slots_[i].ended = false;
    const std::vector<envs::Action> actions(st.actions.begin(), st.actions.end());
    envs_.replay(i, st.env_episode, st.difficulty, actions, [&](size_t t, const envs::StepResult* r) {
      if (r) {
        e.actions.push_back(st.actions[t - 1]);
        e.rewards.push_back(static_cast<float>(r->info.raw_reward));
        e.episode_return += r->info.raw_reward;
      }
      e.obs.push_back(obs_[i].clone());
    });
  }
}

}  // namespace cec::rl
